#include "tracker/baselines/poseonly_tracker.h"

#include <catch2/catch.hpp>

#include "dataset/core/random.h"
#include "tracker/synthetic_scene.h"
#include "tracker/factory/tracker_factory.h"

namespace rrbench {
namespace {

nlohmann::json SmallConfig() {
  return {{"type", "poseonly"}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 128}}}};
}

TEST_CASE("poseonly follows slow motion and always outputs a pose", "[poseonly]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  testing::TestScene scene(asset);
  const Intrinsics camera = testing::TestIntrinsics();
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  Rng rng(21);
  Rigid3d pose = testing::RandomTestPose(rng);
  const testing::TestView first = scene.Render(pose, camera, tof, 0);
  ObjectModel object{asset.mesh, asset.info, asset.name};
  const TrackerFactory factory(SmallConfig(), "test");
  std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, pose, first.visible_mask});
  CHECK(tracker->name() == "poseonly");
  for (int i = 1; i <= 12; ++i) {
    pose = Rigid3d(pose.rotation * AxisAngleRotation(rng.UnitVector(), 2.0 * M_PI / 180.0),
                   pose.translation + Eigen::Vector3d(0.004, -0.002, 0.003));
    const testing::TestView view = scene.Render(pose, camera, tof, i);
    const TrackResult result = tracker->Track(view.frame);
    REQUIRE(result.cam_from_obj.has_value());
    CHECK(result.state == TrackState::kTracking);
    CHECK(result.module_ms.count("refine") == 1);
    CHECK(result.module_ms.count("mask_render") == 1);
    CHECK((result.cam_from_obj->translation - pose.translation).norm() < 0.005);
    CHECK(RotationAngle(result.cam_from_obj->rotation, pose.rotation) < 2.0 * M_PI / 180.0);
    CHECK(result.score > 0.5);
  }
  // The object leaves the view: poseonly has no loss detection and still answers.
  Frame empty = first.frame;
  empty.rgb = cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(90, 90, 90));
  empty.depth = cv::Mat(camera.height, camera.width, CV_32F, cv::Scalar(1.0f));
  const TrackResult lost = tracker->Track(empty);
  CHECK(lost.cam_from_obj.has_value());
  CHECK(lost.state == TrackState::kTracking);
  CHECK(lost.score < 0.5);
}

TEST_CASE("TrackerFactory rejects unknown types and keys", "[tracker_factory]") {
  CHECK_THROWS_WITH(TrackerFactory({{"type", "foundationpose"}}, "config.json"),
                    Catch::Contains("poseonly") && Catch::Contains("config.json"));
  CHECK_THROWS_WITH(TrackerFactory({{"type", "poseonly"}, {"refine", {}}}, "config.json"),
                    Catch::Contains("refine"));
  CHECK_THROWS_WITH(TrackerFactory({{"type", "poseonly"}, {"refiner", {{"tukey", 2}}}}, "config.json"),
                    Catch::Contains("tukey"));
  CHECK_THROWS(TrackerFactory(nlohmann::json::object(), "config.json"));
  const TrackerFactory factory({{"type", "poseonly"}}, "config.json");
  CHECK(factory.resolved_config().at("type") == "poseonly");
  CHECK(factory.resolved_config().at("refiner").contains("region_scales"));
  CHECK(factory.resolved_config().at("viewpoint_model").at("n_divides") == 3);
}

TEST_CASE("TrackStateName names every state", "[tracker]") {
  CHECK(TrackStateName(TrackState::kTracking) == "tracking");
  CHECK(TrackStateName(TrackState::kCorrecting) == "correcting");
  CHECK(TrackStateName(TrackState::kLost) == "lost");
  CHECK(TrackStateName(TrackState::kRecovering) == "recovering");
}

}  // namespace
}  // namespace rrbench
