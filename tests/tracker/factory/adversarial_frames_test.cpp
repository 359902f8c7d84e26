// Property: every tracker the factory makes survives frames a real sensor or a careless caller
// can produce (no depth, NaN or negative depth, saturated or black colour, a first pose behind
// the camera or 100 m away, an empty first mask, a one-triangle model): it does not throw or
// crash, every pose it gives is finite with a proper rotation, and its score and timings are
// finite numbers. Refusing a start it cannot use is allowed as an InputError (one clear line).
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "tracker/factory/tracker_factory.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

nlohmann::json SmallConfig(const std::string& type) {
  return {{"type", type}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 128}}}};
}

bool AllFinite(const nlohmann::json& value) {
  if (value.is_number_float()) return std::isfinite(value.get<double>());
  if (value.is_structured()) {
    for (const nlohmann::json& item : value) {
      if (!AllFinite(item)) return false;
    }
  }
  return true;
}

void CheckResult(const TrackResult& result, const std::string& what) {
  INFO(what);
  if (result.cam_from_obj) {
    CHECK(result.cam_from_obj->translation.allFinite());
    CHECK(IsRotation(result.cam_from_obj->rotation, 1e-6));
  }
  CHECK(std::isfinite(result.score));
  const int state = static_cast<int>(result.state);
  CHECK((state >= static_cast<int>(TrackState::kTracking) && state <= static_cast<int>(TrackState::kRecovering)));
  for (const auto& [module, ms] : result.module_ms) {
    INFO(module);
    CHECK(std::isfinite(ms));
  }
  CHECK(AllFinite(result.signals));
}

// A frame changed in place: depth and colour replaced.
using FrameEdit = std::function<void(Frame&)>;

struct Case {
  std::string name;
  FrameEdit edit_frames;        // applied to every frame, the first included
  bool empty_first_mask = false;
  std::optional<Rigid3d> first_pose;  // instead of the ground truth
  bool one_triangle = false;
};

std::vector<Case> Cases() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Case> cases;
  cases.push_back({"depth all zero (no measurement)", [](Frame& f) { f.depth.setTo(0.0f); }});
  cases.push_back({"depth image empty", [](Frame& f) { f.depth = cv::Mat(); }});
  cases.push_back({"depth all NaN", [nan](Frame& f) { f.depth.setTo(nan); }});
  cases.push_back({"depth NaN on every other row", [nan](Frame& f) {
                     for (int y = 0; y < f.depth.rows; y += 2) f.depth.row(y).setTo(nan);
                   }});
  cases.push_back({"depth negative", [](Frame& f) { f.depth = -f.depth; }});
  cases.push_back({"depth +inf", [](Frame& f) { f.depth.setTo(std::numeric_limits<float>::infinity()); }});
  cases.push_back({"colour saturated", [](Frame& f) { f.rgb.setTo(cv::Scalar(255, 255, 255)); }});
  cases.push_back({"colour black", [](Frame& f) { f.rgb.setTo(cv::Scalar(0, 0, 0)); }});
  cases.push_back({"colour and depth blank", [](Frame& f) {
                     f.rgb.setTo(cv::Scalar(0, 0, 0));
                     f.depth.setTo(0.0f);
                   }});
  cases.push_back({"empty first mask", [](Frame&) {}, true});
  cases.push_back({"first pose behind the camera", [](Frame&) {}, false,
                   Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -0.5))});
  cases.push_back({"first pose at the camera centre", [](Frame&) {}, false,
                   Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.0))});
  cases.push_back({"first pose 100 m away", [](Frame&) {}, false,
                   Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 100.0))});
  cases.push_back({"one-triangle model", [](Frame&) {}, false, std::nullopt, true});
  return cases;
}

Mesh OneTriangle() {
  Mesh mesh;
  mesh.vertices = {{-0.03, -0.02, 0.0}, {0.04, -0.01, 0.0}, {0.0, 0.05, 0.0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  return mesh;
}

TEST_CASE("Every tracker survives adversarial frames: no throw, finite poses and scores", "[tracker][adversarial]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[0];
  testing::TestScene scene(asset);
  const Intrinsics camera = testing::TestIntrinsics(160, 120, 260.0);
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  Rng rng(5);
  const Rigid3d truth = testing::RandomTestPose(rng);
  std::vector<testing::TestView> views;
  for (int i = 0; i < 4; ++i) {
    const Rigid3d pose(truth.rotation * AxisAngleRotation(Eigen::Vector3d::UnitZ(), 0.03 * i),
                       truth.translation + Eigen::Vector3d(0.003 * i, 0.0, 0.0));
    views.push_back(scene.Render(pose, camera, tof, i));
  }
  for (const std::string& type : TrackerFactory::KnownTypes()) {
    const TrackerFactory factory(SmallConfig(type), "test");
    for (const Case& c : Cases()) {
      const std::string what = type + ": " + c.name;
      INFO(what);
      ObjectModel object{asset.mesh, asset.info, asset.name};
      if (c.one_triangle) {
        object.mesh = OneTriangle();
        object.info = ComputeModelInfo(object.mesh);
        object.name = "triangle";
      }
      std::vector<Frame> frames;
      for (const testing::TestView& view : views) {
        Frame frame = view.frame;
        frame.rgb = frame.rgb.clone();
        frame.depth = frame.depth.clone();
        frame.image_id = static_cast<int>(frames.size());
        c.edit_frames(frame);
        frames.push_back(frame);
      }
      TrackerInit init{frames[0], c.first_pose ? *c.first_pose : views[0].cam_from_obj, views[0].visible_mask.clone()};
      if (c.empty_first_mask) init.visible_mask.setTo(0);
      // A start that cannot be used (nothing to learn from) may be refused, but only with an
      // InputError: one clear line, as `rrbench track` reports bad input.
      std::unique_ptr<Tracker> tracker;
      try {
        tracker = factory.Make(object, init);
      } catch (const InputError& error) {
        const std::string message = error.what();
        CHECK(!message.empty());
        CHECK(message.find('\n') == std::string::npos);
        continue;
      }
      for (size_t i = 1; i < frames.size(); ++i) {
        TrackResult result;
        REQUIRE_NOTHROW(result = tracker->Track(frames[i]));
        CheckResult(result, what + ", frame " + std::to_string(i));
      }
      // Back to clean frames after the bad ones: still well-formed.
      TrackResult after;
      REQUIRE_NOTHROW(after = tracker->Track(views[3].frame));
      CheckResult(after, what + ", a clean frame after");
    }
  }
}

}  // namespace
}  // namespace rrbench
