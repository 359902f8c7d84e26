#include "tracker/baselines/gigapose_tracker.h"

#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/surface_sampling.h"
#include "tracker/factory/tracker_factory.h"
#include "tracker/test_sequences.h"

namespace rrbench {
namespace {

using testing::AddS;
using testing::Sequence;
using testing::VanishAndReappear;

nlohmann::json SmallConfig(const std::string& type) {
  return {{"type", type}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 128}}}};
}

/// A procedural asset whose colour is in its mesh (vertex colours), as the benchmark's meshes
/// carry theirs: gigapose's views are renders of the mesh alone.
testing::TestAsset ColouredMeshAsset(int index) {
  testing::TestAsset asset = testing::ProceduralAssets()[index];
  asset.mesh.colors.assign(asset.mesh.vertices.size(), asset.material.albedo);
  return asset;
}

std::vector<TrackResult> Run(const Sequence& sequence, const testing::TestAsset& asset, const nlohmann::json& config) {
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const TrackerFactory factory(config, "test");
  const testing::TestView& first = sequence.views.front();
  std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
  std::vector<TrackResult> results;
  for (size_t i = 1; i < sequence.views.size(); ++i) results.push_back(tracker->Track(sequence.views[i].frame));
  return results;
}

TEST_CASE("RenderViews renders the object in colour from every direction, centred", "[gigapose]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[0];
  const std::vector<RenderedView> views = RenderViews(asset.mesh, Eigen::Vector3d::Zero(), 0.07, 0, 2, 32);
  CHECK(views.size() == 12 * 2);
  for (const RenderedView& view : views) {
    CHECK(view.frame.rgb.type() == CV_8UC3);
    CHECK(view.frame.rgb.size() == cv::Size(64, 64));
    CHECK(view.mask.size() == view.frame.rgb.size());
    const Eigen::Vector2d centre = view.frame.intrinsics.Project(view.cam_from_obj.translation);
    CHECK(std::abs(centre.x() - 31.5) < 1e-6);
    CHECK(std::abs(centre.y() - 31.5) < 1e-6);
    CHECK(cv::countNonZero(view.mask) > 100);
    CHECK(cv::mean(view.frame.rgb, view.mask)[1] > 20.0);  // lit, not black
  }
}

TEST_CASE("gigapose follows slow motion and re-finds an object that jumped out of the refiner's basin",
          "[gigapose]") {
  const testing::TestAsset asset = ColouredMeshAsset(0);
  const int before = 6, absent = 1, after = 4;
  // One frame away, then back 16 cm (about 85 px, 1.5 sizes) from where it left, turned by 20 degrees.
  const Sequence sequence =
      VanishAndReappear(asset, before, absent, after, 20.0, Eigen::Vector3d(0.15, -0.06, 0.5), 260.0);
  const std::vector<Eigen::Vector3d> points = SampleSurface(asset.mesh, 300, 3).points;
  const double threshold = 0.1 * asset.info.diameter;
  const int reappear = before + 1 + absent;
  auto correct_after = [&](const std::vector<TrackResult>& results) {
    int correct = 0;
    for (int i = reappear; i < static_cast<int>(sequence.views.size()); ++i) {
      const TrackResult& result = results[i - 1];
      correct += result.cam_from_obj && AddS(points, *result.cam_from_obj, sequence.views[i].cam_from_obj) < threshold;
    }
    return correct;
  };
  const std::vector<TrackResult> giga = Run(sequence, asset, SmallConfig("gigapose"));
  for (int i = 1; i <= before; ++i) {
    const TrackResult& result = giga[i - 1];
    INFO("frame " << i << " signals " << result.signals.dump());
    REQUIRE(result.cam_from_obj.has_value());
    CHECK(result.state == TrackState::kTracking);
    CHECK((result.cam_from_obj->translation - sequence.views[i].cam_from_obj.translation).norm() < 0.005);
    CHECK(result.module_ms.count("detect") == 1);
  }
  const int giga_correct = correct_after(giga);
  const int poseonly_correct = correct_after(Run(sequence, asset, SmallConfig("poseonly")));
  INFO("correct after the jump: gigapose " << giga_correct << ", poseonly " << poseonly_correct << " of " << after);
  CHECK(giga_correct >= after - 1);
  CHECK(poseonly_correct == 0);
}

TEST_CASE("gigapose is deterministic", "[gigapose]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[0];
  const Sequence sequence = VanishAndReappear(asset, 3, 1, 3, 20.0, Eigen::Vector3d(0.06, 0.02, 0.5), 260.0);
  const std::vector<TrackResult> a = Run(sequence, asset, SmallConfig("gigapose"));
  const std::vector<TrackResult> b = Run(sequence, asset, SmallConfig("gigapose"));
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].cam_from_obj.has_value());
    REQUIRE(b[i].cam_from_obj.has_value());
    CHECK(a[i].cam_from_obj->translation == b[i].cam_from_obj->translation);
    CHECK(a[i].cam_from_obj->rotation == b[i].cam_from_obj->rotation);
    CHECK(a[i].score == b[i].score);
  }
}

TEST_CASE("GigaPoseOptions keeps its one-scale detector default under partial overrides, and rejects bad values",
          "[gigapose]") {
  const GigaPoseOptions options = GigaPoseOptions::FromJson({{"detector", {{"min_similarity", 0.8}}}}, "config.json");
  CHECK(options.detector.template_scales == std::vector<double>{1.0});
  CHECK(options.detector.min_similarity == 0.8);
  CHECK(GigaPoseOptions::FromJson(options.ToJson(), "round trip").ToJson() == options.ToJson());
  CHECK_THROWS_AS(GigaPoseOptions::FromJson({{"view_size_px", 4}}, "config.json"), InputError);
  CHECK_THROWS_WITH(GigaPoseOptions::FromJson({{"detections", 0}}, "config.json"),
                    Catch::Contains("detections") && Catch::Contains("config.json"));
}

}  // namespace
}  // namespace rrbench
