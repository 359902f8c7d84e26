#include "tracker/baselines/rgbtrack_tracker.h"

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

nlohmann::json SmallConfig() {
  return {{"type", "rgbtrack"}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 128}}}};
}

std::vector<TrackResult> Run(const Sequence& sequence, const testing::TestAsset& asset, const nlohmann::json& config) {
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const TrackerFactory factory(config, "test");
  const testing::TestView& first = sequence.views.front();
  std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
  CHECK(tracker->name() == "rgbtrack");
  std::vector<TrackResult> results;
  for (size_t i = 1; i < sequence.views.size(); ++i) results.push_back(tracker->Track(sequence.views[i].frame));
  return results;
}

TEST_CASE("rgbtrack follows slow motion with its box tracker and the refiner", "[rgbtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const Sequence sequence = VanishAndReappear(asset, 12, 0, 0);
  const std::vector<TrackResult> results = Run(sequence, asset, SmallConfig());
  for (size_t i = 0; i < results.size(); ++i) {
    const TrackResult& result = results[i];
    INFO("frame " << i + 1 << " signals " << result.signals.dump());
    REQUIRE(result.cam_from_obj.has_value());
    CHECK(result.state == TrackState::kTracking);
    CHECK((result.cam_from_obj->translation - sequence.views[i + 1].cam_from_obj.translation).norm() < 0.005);
    CHECK(result.signals.at("iou").get<double>() >= RGBTrackOptions().min_box_iou);
    CHECK(result.module_ms.count("box_tracker") == 1);
    CHECK(result.module_ms.count("kalman") == 1);
  }
}

TEST_CASE("rgbtrack says lost while the object is away and re-finds it with the detector", "[rgbtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const int before = 8, absent = 6, after = 10;
  // The same aspect, 10 cm (about 50 px) from where it left, about 55 px across: the detector's
  // first view holds it.
  const Sequence sequence =
      VanishAndReappear(asset, before, absent, after, 0.0, Eigen::Vector3d(0.09, -0.04, 0.5), 260.0);
  const std::vector<Eigen::Vector3d> points = SampleSurface(asset.mesh, 300, 3).points;
  const std::vector<TrackResult> results = Run(sequence, asset, SmallConfig());
  const int reappear = before + 1 + absent;
  int lost = 0, recovered_at = -1;
  for (size_t i = 1; i < sequence.views.size(); ++i) {
    const TrackResult& result = results[i - 1];
    INFO("frame " << i << " state " << TrackStateName(result.state) << " signals " << result.signals.dump());
    if (!sequence.visible[i]) {
      lost += result.state == TrackState::kLost;
      continue;
    }
    const bool correct = result.state == TrackState::kTracking && result.cam_from_obj &&
                         AddS(points, *result.cam_from_obj, sequence.views[i].cam_from_obj) < 0.1 * asset.info.diameter;
    if (static_cast<int>(i) >= reappear && correct && recovered_at < 0) recovered_at = static_cast<int>(i) - reappear;
  }
  INFO("lost in " << lost << " of " << absent << " absent frames; recovered after " << recovered_at << " frames");
  CHECK(lost >= absent - 1);
  CHECK(recovered_at >= 0);
  // The whole frame is searched every full_frame_interval frames.
  CHECK(recovered_at <= RGBTrackOptions().full_frame_interval);
}

TEST_CASE("rgbtrack is deterministic", "[rgbtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[0];
  const Sequence sequence = VanishAndReappear(asset, 5, 3, 5, 20.0, Eigen::Vector3d(0.06, 0.02, 0.5));
  const std::vector<TrackResult> a = Run(sequence, asset, SmallConfig());
  const std::vector<TrackResult> b = Run(sequence, asset, SmallConfig());
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].state == b[i].state);
    REQUIRE(a[i].cam_from_obj.has_value() == b[i].cam_from_obj.has_value());
    if (a[i].cam_from_obj) {
      CHECK(a[i].cam_from_obj->translation == b[i].cam_from_obj->translation);
      CHECK(a[i].cam_from_obj->rotation == b[i].cam_from_obj->rotation);
    }
    CHECK(a[i].score == b[i].score);
  }
}

TEST_CASE("RGBTrackOptions rejects unknown keys and bad values, and round-trips", "[rgbtrack]") {
  CHECK_THROWS_AS(RGBTrackOptions::FromJson({{"min_box_iou", 1.5}}, "config.json"), InputError);
  CHECK_THROWS_AS(RGBTrackOptions::FromJson({{"box_tracker", {{"psr_threshold", -1.0}}}}, "config.json"), InputError);
  CHECK_THROWS_AS(RGBTrackOptions::FromJson({{"kalman", {{"rotation_measurement", 0.0}}}}, "config.json"), InputError);
  CHECK_THROWS_WITH(RGBTrackOptions::FromJson({{"full_frame_intervall", 3}}, "config.json"),
                    Catch::Contains("full_frame_intervall") && Catch::Contains("config.json"));
  RGBTrackOptions options;
  options.min_box_iou = 0.25;
  options.box_tracker.psr_threshold = 0.05;
  const RGBTrackOptions back = RGBTrackOptions::FromJson(options.ToJson(), "round trip");
  CHECK(back.ToJson() == options.ToJson());
}

}  // namespace
}  // namespace rrbench
