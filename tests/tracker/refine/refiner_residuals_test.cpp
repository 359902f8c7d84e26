#include "tracker/refine/refiner_residuals.h"

#include <catch2/catch.hpp>

#include "dataset/core/random.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

/// Central differences of `residual(ApplyStep(pose, h e_i))` over the six step coordinates.
template <typename Residual>
Vector6d NumericJacobian(const Rigid3d& pose, Residual residual) {
  const double h = 1e-6;
  Vector6d jacobian;
  for (int i = 0; i < 6; ++i) {
    Vector6d step = Vector6d::Zero();
    step[i] = h;
    jacobian[i] = (residual(ApplyStep(pose, step)) - residual(ApplyStep(pose, -step))) / (2.0 * h);
  }
  return jacobian;
}

TEST_CASE("The refiner's region and depth Jacobians match finite differences", "[refiner_residuals]") {
  const Intrinsics k = testing::TestIntrinsics(640, 480, 600.0);
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Rigid3d pose = testing::RandomTestPose(rng);
    const Eigen::Vector3d point_in_obj = 0.05 * rng.UnitVector();
    const Eigen::Vector3d normal_in_obj = rng.UnitVector();
    const Eigen::Vector2d center_px(rng.Uniform(100, 500), rng.Uniform(100, 400));
    const Eigen::Vector2d normal_px = Eigen::Vector2d(rng.Normal(), rng.Normal()).normalized();
    const double target_px = rng.Uniform(-3, 3);
    const Eigen::Vector3d observed_in_cam = pose * point_in_obj + 0.01 * rng.UnitVector();

    Vector6d region;
    const double r = RegionResidual(k, pose, point_in_obj, center_px, normal_px, target_px, &region);
    CHECK(r == Approx(RegionResidual(k, pose, point_in_obj, center_px, normal_px, target_px, nullptr)));
    const Vector6d region_numeric = NumericJacobian(pose, [&](const Rigid3d& p) {
      return RegionResidual(k, p, point_in_obj, center_px, normal_px, target_px, nullptr);
    });
    INFO("region " << region.transpose() << " vs " << region_numeric.transpose());
    CHECK((region - region_numeric).norm() < 1e-5 * std::max(1.0, region.norm()));

    Vector6d depth;
    DepthResidual(pose.Inverse(), point_in_obj, normal_in_obj, observed_in_cam, &depth);
    const Vector6d depth_numeric = NumericJacobian(pose, [&](const Rigid3d& p) {
      return DepthResidual(p.Inverse(), point_in_obj, normal_in_obj, observed_in_cam, nullptr);
    });
    INFO("depth " << depth.transpose() << " vs " << depth_numeric.transpose());
    CHECK((depth - depth_numeric).norm() < 1e-6);
  }
}

TEST_CASE("Residuals vanish where the model meets the measurement", "[refiner_residuals]") {
  const Intrinsics k = testing::TestIntrinsics();
  Rng rng(6);
  const Rigid3d pose = testing::RandomTestPose(rng);
  const Eigen::Vector3d point_in_obj(0.01, -0.02, 0.03);
  const Eigen::Vector2d center_px = k.Project(pose * point_in_obj) - Eigen::Vector2d(1.5, 0.0);
  // The projection lies 1.5 px along +x from the line centre: residual 0 for that target.
  CHECK(RegionResidual(k, pose, point_in_obj, center_px, {1.0, 0.0}, 1.5, nullptr) ==
        Approx(0.0).margin(1e-9));
  const Eigen::Vector3d normal_in_obj = Eigen::Vector3d(1, 2, 2).normalized();
  // An observed point in the tangent plane, and one 4 mm in front of it along the normal.
  const Eigen::Vector3d tangent = normal_in_obj.cross(Eigen::Vector3d::UnitX()).normalized();
  CHECK(DepthResidual(pose.Inverse(), point_in_obj, normal_in_obj, pose * (point_in_obj + 0.02 * tangent),
                      nullptr) == Approx(0.0).margin(1e-12));
  CHECK(DepthResidual(pose.Inverse(), point_in_obj, normal_in_obj,
                      pose * (point_in_obj + 0.004 * normal_in_obj), nullptr) == Approx(-0.004));
}

TEST_CASE("ApplyStep is the identity for a zero step and moves in the object frame", "[refiner_residuals]") {
  Rng rng(7);
  const Rigid3d pose = testing::RandomTestPose(rng);
  const Rigid3d same = ApplyStep(pose, Vector6d::Zero());
  CHECK((same.rotation - pose.rotation).norm() < 1e-15);
  CHECK((same.translation - pose.translation).norm() < 1e-15);
  Vector6d step = Vector6d::Zero();
  step.tail<3>() = Eigen::Vector3d(0.01, 0.0, 0.0);
  const Rigid3d moved = ApplyStep(pose, step);
  CHECK((moved.translation - (pose.translation + 0.01 * pose.rotation.col(0))).norm() < 1e-15);
  step.setZero();
  step[2] = 0.3;
  CHECK(RotationAngle(ApplyStep(pose, step).rotation, pose.rotation) == Approx(0.3));
}

}  // namespace
}  // namespace rrbench
