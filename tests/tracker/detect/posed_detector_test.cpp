#include "tracker/detect/posed_detector.h"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "tracker/core/viewpoint_compensation.h"
#include "tracker/detect/linemod_detector.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

Rigid3d ViewPose(double range, const Eigen::Vector2d& offset) {
  const Eigen::Matrix3d rotation = AxisAngleRotation(Eigen::Vector3d(1.0, 0.4, 0.2).normalized(), 2.2);
  return Rigid3d(rotation, Eigen::Vector3d(offset.x() * range, offset.y() * range, range));
}

TEST_CASE("PosedDetector turns a detection into the pose the object has there", "[detect]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  testing::TestScene scene(asset);
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  const Intrinsics k = testing::TestIntrinsics(320, 240, 260.0);
  const testing::TestView view = scene.Render(ViewPose(0.6, {-0.1, -0.05}), k, tof, 1);
  PosedDetector detector(std::make_unique<LineModDetector>());
  REQUIRE(detector.AddView(view.frame, view.visible_mask, view.cam_from_obj).added);
  REQUIRE(detector.view_count() == 1);
  // The same view of the object elsewhere in the image: the pose is the view's, moved there
  // with viewpoint compensation (the object's rotation in the camera changes with the ray).
  const Rigid3d moved = ViewPose(0.6, {0.12, 0.06});
  const Rigid3d truth(ViewpointCompensation(k, k.Project(moved.translation)) *
                          ViewpointCompensation(k, k.Project(view.cam_from_obj.translation)).transpose() *
                          view.cam_from_obj.rotation,
                      moved.translation);
  const testing::TestView there = scene.Render(truth, k, tof, 2);
  const double size = std::sqrt(static_cast<double>(cv::boundingRect(there.visible_mask).area()));
  const std::vector<Detection> found = detector.detector().Detect(there.frame.rgb, cv::Rect(0, 0, k.width, k.height), size);
  REQUIRE(!found.empty());
  const std::optional<Rigid3d> pose = detector.PoseOf(found.front(), there.frame, 0.03);
  REQUIRE(pose.has_value());
  CHECK((pose->translation - truth.translation).norm() < 0.1 * asset.info.diameter);
  CHECK(RotationAngle(pose->rotation, truth.rotation) < 3.0 * M_PI / 180.0);
  // Without depth, the depth comes from the detection's scale.
  Frame no_depth = there.frame;
  no_depth.depth = cv::Mat();
  const std::optional<Rigid3d> scaled = detector.PoseOf(found.front(), no_depth, 0.03);
  REQUIRE(scaled.has_value());
  CHECK(std::abs(scaled->translation.z() - truth.translation.z()) < 0.15 * truth.translation.z());
}

TEST_CASE("PosedDetector refuses a view behind the camera and an unknown detection", "[detect]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[0];
  testing::TestScene scene(asset);
  const Intrinsics k = testing::TestIntrinsics();
  const testing::TestView view = scene.Render(ViewPose(0.5, {0.0, 0.0}), k, SensorModel{}, 1);
  PosedDetector detector(std::make_unique<LineModDetector>());
  const Rigid3d behind(view.cam_from_obj.rotation, Eigen::Vector3d(0.0, 0.0, -0.5));
  const ViewOutcome refused = detector.AddView(view.frame, view.visible_mask, behind);
  CHECK_FALSE(refused.added);
  CHECK(refused.Reason().find("in front of the camera") != std::string::npos);
  CHECK(detector.view_count() == 0);
  Detection unknown;
  unknown.view = 0;
  CHECK_THROWS_AS(detector.PoseOf(unknown, view.frame, 0.03), std::invalid_argument);
}

TEST_CASE("SurfaceDepthNear takes the median of the measurements near the guess in the box's centre", "[detect]") {
  cv::Mat depth(40, 40, CV_32F, cv::Scalar(3.0f));       // background
  depth(cv::Rect(10, 10, 20, 20)).setTo(cv::Scalar(1.0f));  // the object
  depth.at<float>(20, 20) = 0.0f;                          // a hole
  CHECK(SurfaceDepthNear(depth, cv::Rect2d(10, 10, 20, 20), 1.1) == Approx(1.0));
  CHECK(SurfaceDepthNear(depth, cv::Rect2d(10, 10, 20, 20), 2.0) == 0.0);  // nothing within 40%
  CHECK(SurfaceDepthNear(cv::Mat(), cv::Rect2d(10, 10, 20, 20), 1.0) == 0.0);
}

}  // namespace
}  // namespace rrbench
