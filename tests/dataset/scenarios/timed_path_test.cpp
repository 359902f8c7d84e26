#include "dataset/scenarios/timed_path.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

std::vector<Eigen::Vector3d> FigureEight(double radius) {
  std::vector<Eigen::Vector3d> waypoints;
  for (int i = 0; i < 12; ++i) {
    const double angle = 2.0 * M_PI * i / 12;
    waypoints.emplace_back(radius * std::sin(angle), radius * std::sin(angle) * std::cos(angle), 1.5 + 0.3 * std::cos(angle));
  }
  return waypoints;
}

// Largest speed and acceleration of the motion sampled at `frame_rate`, by finite differences of
// the sampled positions, as a camera would see it.
std::pair<double, double> SampledExtremes(const TimedPath& path, double frame_rate) {
  const double dt = 1.0 / frame_rate;
  double max_speed = 0.0, max_acceleration = 0.0;
  const int frames = static_cast<int>(path.Duration() * frame_rate);
  for (int k = 1; k + 1 < frames; ++k) {
    const Eigen::Vector3d previous = path.Position((k - 1) * dt), current = path.Position(k * dt),
                          next = path.Position((k + 1) * dt);
    max_speed = std::max(max_speed, (next - current).norm() / dt);
    max_acceleration = std::max(max_acceleration, (next - 2.0 * current + previous).norm() / (dt * dt));
  }
  return {max_speed, max_acceleration};
}

TEST_CASE("A timed path never exceeds its speed and acceleration limits", "[timed_path]") {
  const MotionLimits limits{7.0, 15.0};
  Rng rng(41);
  for (int trial = 0; trial < 12; ++trial) {
    const bool closed = trial % 2 == 0;
    std::vector<Eigen::Vector3d> waypoints;
    if (trial < 2) {
      waypoints = FigureEight(6.0);
    } else {
      const int count = static_cast<int>(rng.UniformInt(3, 9));
      for (int i = 0; i < count; ++i) {
        waypoints.emplace_back(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(0.5, 4));
      }
    }
    const TimedPath path(waypoints, closed, limits);
    for (double frame_rate : {30.0, 60.0, 240.0}) {
      const auto [speed, acceleration] = SampledExtremes(path, frame_rate);
      INFO("trial " << trial << " at " << frame_rate << " fps");
      CHECK(speed <= limits.max_speed);
      CHECK(acceleration <= limits.max_acceleration);
    }
    // The path goes through every waypoint.
    for (const Eigen::Vector3d& waypoint : waypoints) {
      double closest = 1e9;
      for (double t = 0.0; t < path.Duration(); t += 1e-3) closest = std::min(closest, (path.Position(t) - waypoint).norm());
      CHECK(closest < 0.02);
    }
  }
}

TEST_CASE("A long straight path reaches the speed limit and an open path starts at rest", "[timed_path]") {
  const TimedPath path({{0, 0, 1}, {50, 0, 1}, {100, 0, 1}}, false, MotionLimits{7.0, 15.0});
  CHECK(path.Velocity(path.Duration() / 2, 1e-2).norm() == Approx(0.95 * 7.0).epsilon(0.01));
  CHECK(path.Velocity(0.005, 0.005).norm() < 0.5);
  CHECK(path.Position(0.0).isApprox(Eigen::Vector3d(0, 0, 1)));
  CHECK((path.Position(path.Duration()) - Eigen::Vector3d(100, 0, 1)).norm() < 1e-6);
}

TEST_CASE("Bad motion limits are rejected", "[timed_path]") {
  CHECK_THROWS_WITH((MotionLimits{-7.0, 15.0}.Check("drone.json")),
                    Catch::Contains("drone.json") && Catch::Contains("max_speed"));
  CHECK_THROWS_AS((MotionLimits{7.0, 0.0}.Check("drone.json")), InputError);
  CHECK_NOTHROW(MotionLimits{7.0, 15.0}.Check());
}

}  // namespace
}  // namespace rrbench
