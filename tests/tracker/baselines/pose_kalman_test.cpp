#include "tracker/baselines/pose_kalman.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

TEST_CASE("PoseKalman predicts constant-velocity motion once it has seen it", "[pose_kalman]") {
  const Eigen::Vector3d step(0.01, -0.004, 0.002);
  const Eigen::Matrix3d turn = AxisAngleRotation(Eigen::Vector3d(0.3, 1.0, -0.2).normalized(), 0.05);
  Rigid3d truth(AxisAngleRotation(Eigen::Vector3d::UnitX(), 0.4), Eigen::Vector3d(0.1, 0.0, 0.8));
  PoseKalman filter(truth, 0.1);
  // At rest at first: the prediction is the start.
  {
    PoseKalman fresh(truth, 0.1);
    const Rigid3d predicted = fresh.Predict();
    CHECK((predicted.translation - truth.translation).norm() < 1e-12);
    CHECK(RotationAngle(predicted.rotation, truth.rotation) < 1e-9);
  }
  for (int i = 0; i < 30; ++i) {
    filter.Predict();
    truth = Rigid3d(turn * truth.rotation, truth.translation + step);
    filter.Correct(truth);
  }
  const Rigid3d next(turn * truth.rotation, truth.translation + step);
  const Rigid3d predicted = filter.Predict();
  CHECK((predicted.translation - next.translation).norm() < 1e-4);
  CHECK(RotationAngle(predicted.rotation, next.rotation) < 1e-3);
  // Without corrections it coasts on at the same velocity.
  const Rigid3d coasted = filter.Predict();
  CHECK((coasted.translation - (next.translation + step)).norm() < 2e-4);
  // Reset: at rest again.
  filter.Reset(truth);
  CHECK((filter.Predict().translation - truth.translation).norm() < 1e-12);
}

TEST_CASE("PoseKalman smooths a noisy measurement towards its prediction", "[pose_kalman]") {
  const Rigid3d start(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 1.0));
  PoseKalman filter(start, 0.1);
  filter.Predict();
  const Rigid3d jump(AxisAngleRotation(Eigen::Vector3d::UnitZ(), 0.2), Eigen::Vector3d(0.05, 0.0, 1.0));
  const Rigid3d filtered = filter.Correct(jump);
  CHECK(filtered.translation.x() > 0.0);
  CHECK(filtered.translation.x() < 0.05);
  const double angle = RotationAngle(filtered.rotation, start.rotation);
  CHECK(angle > 0.0);
  CHECK(angle < 0.2);
}

TEST_CASE("PoseKalmanOptions rejects non-positive noise", "[pose_kalman]") {
  CHECK_THROWS_AS(PoseKalmanOptions::FromJson({{"translation_measurement", 0.0}}, "config.json"), InputError);
  CHECK_THROWS_AS(PoseKalmanOptions::FromJson({{"jerk", 1.0}}, "config.json"), InputError);
  CHECK_THROWS_AS(PoseKalman(Rigid3d(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rrbench
