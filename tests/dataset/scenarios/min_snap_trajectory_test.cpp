#include "dataset/scenarios/min_snap_trajectory.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/scenarios/quadrotor_attitude.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

// A random closed course: waypoints around a circle with random radius and height.
std::vector<Eigen::Vector3d> RandomLoop(Rng& rng) {
  std::vector<Eigen::Vector3d> waypoints;
  const int count = static_cast<int>(rng.UniformInt(4, 14));
  const double size = rng.Uniform(1.5, 6.0);
  for (int i = 0; i < count; ++i) {
    const double angle = 2.0 * M_PI * (i + rng.Uniform(-0.2, 0.2)) / count;
    const double radius = size * rng.Uniform(0.6, 1.3);
    waypoints.emplace_back(radius * std::cos(angle), radius * std::sin(angle), rng.Uniform(1.0, 2.5));
  }
  return waypoints;
}

const FlightLimits kLimits{MotionLimits{7.0, 15.0}, 6.0};

TEST_CASE("A minimum-snap loop passes through its waypoints with continuous derivatives up to snap", "[min_snap_trajectory]") {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<Eigen::Vector3d> waypoints = RandomLoop(rng);
    const MinSnapTrajectory path(waypoints, kLimits);
    const std::vector<double> durations = path.SegmentDurations();
    REQUIRE(durations.size() == waypoints.size());
    double start = 0.0;
    for (size_t i = 0; i < waypoints.size(); ++i) {
      INFO("trial " << trial << " waypoint " << i);
      CHECK((path.Position(start) - waypoints[i]).norm() < 1e-6);
      for (int order = 0; order <= 4; ++order) {
        // Just before and just after the knot: the two segments' polynomials agree.
        const double epsilon = 1e-7;
        const Eigen::Vector3d before = path.Derivative(start - epsilon, order), after = path.Derivative(start + epsilon, order);
        const double scale = 1.0 + before.norm();
        CHECK((before - after).norm() / scale < 1e-3);
      }
      start += durations[i];
    }
    CHECK(start == Approx(path.Duration()));
    // Periodic: one period later, the same state.
    CHECK((path.Velocity(0.3) - path.Velocity(0.3 + path.Duration())).norm() < 1e-6);
  }
}

TEST_CASE("A minimum-snap loop stays within its speed, acceleration, tilt and tilt-rate limits", "[min_snap_trajectory]") {
  Rng rng(5);
  const double tilt_bound = LevelFlightTiltBound(kLimits.motion.max_acceleration);
  CHECK(tilt_bound == Approx(std::atan(15.0 / 9.81)));
  for (int trial = 0; trial < 20; ++trial) {
    const MinSnapTrajectory path(RandomLoop(rng), kLimits);
    double fastest = 0.0, hardest = 0.0, steepest = 0.0, fastest_tilt = 0.0;
    for (double t = 0.0; t < path.Duration(); t += 0.002) {
      const Eigen::Vector3d acceleration = path.Acceleration(t), thrust = acceleration + Eigen::Vector3d(0, 0, kGravity);
      fastest = std::max(fastest, path.Velocity(t).norm());
      hardest = std::max(hardest, acceleration.norm());
      steepest = std::max(steepest, std::atan2(thrust.head<2>().norm(), thrust.z()));
      fastest_tilt = std::max(fastest_tilt, ThrustAxisRate(acceleration, path.Jerk(t)));
    }
    INFO("trial " << trial << ": speed " << fastest << ", acceleration " << hardest << ", tilt " << steepest
                  << ", tilt rate " << fastest_tilt);
    CHECK(fastest <= kLimits.motion.max_speed);
    CHECK(hardest <= kLimits.motion.max_acceleration);
    CHECK(steepest <= tilt_bound);
    CHECK(fastest_tilt <= kLimits.max_tilt_rate);
    // The time allocation uses the limits rather than crawling: some limit is nearly reached.
    CHECK(std::max({fastest / kLimits.motion.max_speed, hardest / kLimits.motion.max_acceleration, steepest / tilt_bound,
                    fastest_tilt / kLimits.max_tilt_rate}) > 0.8);
  }
}

TEST_CASE("Analytic derivatives agree with finite differences of the position", "[min_snap_trajectory]") {
  Rng rng(3);
  const MinSnapTrajectory path(RandomLoop(rng), kLimits);
  const double h = 1e-4;
  for (double t = 0.1; t < path.Duration(); t += 0.37) {
    for (int order = 1; order <= 4; ++order) {
      const Eigen::Vector3d numeric = (path.Derivative(t + h, order - 1) - path.Derivative(t - h, order - 1)) / (2.0 * h);
      CHECK((numeric - path.Derivative(t, order)).norm() < 1e-4 * (1.0 + numeric.norm()));
    }
  }
}

TEST_CASE("A minimum-snap loop rejects bad input", "[min_snap_trajectory]") {
  CHECK_THROWS_AS(MinSnapTrajectory({{0, 0, 1}, {1, 0, 1}}, kLimits), InputError);
  CHECK_THROWS_AS(MinSnapTrajectory({{0, 0, 1}, {1, 0, 1}, {1, 0, 1}}, kLimits), InputError);
  FlightLimits bad = kLimits;
  bad.max_tilt_rate = 0.0;
  CHECK_THROWS_AS(MinSnapTrajectory({{0, 0, 1}, {1, 0, 1}, {1, 1, 1}}, bad), InputError);
}

}  // namespace
}  // namespace rrbench
