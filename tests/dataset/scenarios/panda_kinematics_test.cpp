#include "dataset/scenarios/panda_kinematics.h"

#include <catch2/catch.hpp>

#include "dataset/core/random.h"

namespace rrbench {
namespace {

TEST_CASE("The ready configuration puts the hand above the base, pointing down", "[panda]") {
  const PandaJoints ready = PandaKinematics::ReadyJoints();
  REQUIRE(PandaKinematics::WithinLimits(ready));
  const Rigid3d tcp = PandaKinematics::ToolCentrePoint(ready);
  // Franka's published flange height at the ready pose is 0.5903 m, 0.3069 m in front of the base.
  const Rigid3d flange = PandaKinematics::LinkFrames(ready)[7];
  CHECK(flange.translation.x() == Approx(0.3069).margin(1e-4));
  CHECK(flange.translation.z() == Approx(0.5903).margin(1e-4));
  CHECK(tcp.translation.z() == Approx(0.5903 - 0.1034).margin(1e-4));
  CHECK(tcp.rotation.col(2).dot(-Eigen::Vector3d::UnitZ()) == Approx(1.0).margin(1e-9));
  // The base of the arm is 0.333 m below joint 2.
  CHECK(PandaKinematics::LinkFrames(ready)[1].translation.z() == Approx(0.333));
}

TEST_CASE("Inverse kinematics reaches top-down grasps over a table within 5 mm, inside the limits", "[panda]") {
  Rng rng(51);
  int reached = 0;
  const int trials = 60;
  for (int trial = 0; trial < trials; ++trial) {
    // Targets where a table's objects are: 0.35-0.65 m in front, +-0.3 m sideways, 0.05-0.3 m up.
    const Eigen::Vector3d position(rng.Uniform(0.35, 0.65), rng.Uniform(-0.3, 0.3), rng.Uniform(0.05, 0.3));
    const double yaw = rng.Uniform(-M_PI / 2, M_PI / 2);
    const Eigen::Matrix3d down = AxisAngleRotation(Eigen::Vector3d::UnitZ(), yaw) *
                                 AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI);
    const Rigid3d target(down, position);
    const auto joints = PandaKinematics::SolveIk(target, PandaKinematics::ReadyJoints());
    if (!joints) continue;
    ++reached;
    REQUIRE(PandaKinematics::WithinLimits(*joints));
    const Rigid3d tcp = PandaKinematics::ToolCentrePoint(*joints);
    REQUIRE((tcp.translation - position).norm() < 0.005);
    REQUIRE(RotationAngle(tcp.rotation, down) < 0.01);
  }
  CHECK(reached == trials);
}

TEST_CASE("Forward kinematics agrees with a finite-difference Jacobian direction", "[panda]") {
  Rng rng(52);
  for (int trial = 0; trial < 20; ++trial) {
    PandaJoints joints;
    for (int i = 0; i < 7; ++i) {
      joints[i] = rng.Uniform(PandaKinematics::LowerLimits()[i], PandaKinematics::UpperLimits()[i]);
    }
    const auto frames = PandaKinematics::LinkFrames(joints);
    const Eigen::Vector3d tcp = PandaKinematics::ToolCentrePoint(joints).translation;
    for (int i = 0; i < 7; ++i) {
      PandaJoints moved = joints;
      moved[i] += 1e-6;
      const Eigen::Vector3d numeric = (PandaKinematics::ToolCentrePoint(moved).translation - tcp) / 1e-6;
      const Eigen::Vector3d analytic = frames[i].rotation.col(2).cross(tcp - frames[i].translation);
      REQUIRE((numeric - analytic).norm() < 1e-5);
    }
  }
}

}  // namespace
}  // namespace rrbench
