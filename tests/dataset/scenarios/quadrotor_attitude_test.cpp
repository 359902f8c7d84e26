#include "dataset/scenarios/quadrotor_attitude.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "dataset/core/rigid3.h"

namespace rrbench {
namespace {

TEST_CASE("The flat attitude has its thrust axis along a + g and its nose towards the heading", "[quadrotor_attitude]") {
  Rng rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d acceleration(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-5, 5));
    const double heading = rng.Uniform(-M_PI, M_PI);
    const Eigen::Matrix3d world_from_body = FlatAttitude(acceleration, heading);
    CHECK(IsRotation(world_from_body, 1e-9));
    const Eigen::Vector3d thrust = acceleration + Eigen::Vector3d(0, 0, kGravity);
    CHECK(world_from_body.col(2).isApprox(thrust.normalized(), 1e-9));
    // The heading direction lies in the body's x-z plane, ahead of the nose.
    const Eigen::Vector3d course(std::cos(heading), std::sin(heading), 0.0);
    CHECK(std::abs(world_from_body.col(1).dot(course)) < 1e-9);
    CHECK(world_from_body.col(0).dot(course) > 0.0);
  }
  CHECK(FlatAttitude(Eigen::Vector3d::Zero(), 0.0).isApprox(Eigen::Matrix3d::Identity()));
}

TEST_CASE("The thrust axis rate matches the finite difference of the thrust axis", "[quadrotor_attitude]") {
  // a(t) = (3 sin t, 2 cos 2t, sin 3t), j = a'(t).
  auto acceleration = [](double t) { return Eigen::Vector3d(3 * std::sin(t), 2 * std::cos(2 * t), std::sin(3 * t)); };
  auto jerk = [](double t) { return Eigen::Vector3d(3 * std::cos(t), -4 * std::sin(2 * t), 3 * std::cos(3 * t)); };
  auto axis = [&](double t) { return (acceleration(t) + Eigen::Vector3d(0, 0, kGravity)).normalized(); };
  for (double t = 0.0; t < 6.0; t += 0.5) {
    const double h = 1e-5;
    const double numeric = (axis(t + h) - axis(t - h)).norm() / (2 * h);
    CHECK(ThrustAxisRate(acceleration(t), jerk(t)) == Approx(numeric).epsilon(1e-5));
  }
}

TEST_CASE("The heading follows the velocity at a bounded rate, continuously, and holds in a hover", "[quadrotor_attitude]") {
  HeadingFollower::Options options;
  options.max_yaw_rate = 2.0;
  HeadingFollower heading(0.0, options);
  const double dt = 0.01;
  // Fly circles at 3 m/s with a 1.5 s period (yaw rate 4.2 rad/s > the bound), then reverse.
  double previous = heading.heading();
  double largest_step = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double angle = 2.0 * M_PI * k * dt / 1.5 * (k < 600 ? 1.0 : -1.0);
    heading.Step(3.0 * Eigen::Vector3d(-std::sin(angle), std::cos(angle), 0.0), dt);
    largest_step = std::max(largest_step, std::abs(heading.heading() - previous));
    previous = heading.heading();
  }
  CHECK(largest_step <= options.max_yaw_rate * dt + 1e-12);
  CHECK(largest_step > 0.9 * options.max_yaw_rate * dt);  // the bound is what limits it
  // A slow steady course is reached and then held exactly.
  HeadingFollower slow(0.0, options);
  for (int k = 0; k < 500; ++k) slow.Step(Eigen::Vector3d(0.0, 2.0, 0.0), dt);
  CHECK(slow.heading() == Approx(M_PI / 2).margin(1e-9));
  // Hovering (no horizontal speed) keeps the nose where it is.
  const double before = slow.heading();
  for (int k = 0; k < 100; ++k) slow.Step(Eigen::Vector3d(0.0, 0.0, 0.5), dt);
  CHECK(slow.heading() == before);
  // Crossing the +-pi wrap-around does not jump.
  HeadingFollower wrap(M_PI - 0.05, options);
  wrap.Step(Eigen::Vector3d(-1.0, -0.1, 0.0), dt);
  CHECK(std::abs(wrap.heading() - (M_PI - 0.05)) <= options.max_yaw_rate * dt + 1e-12);
  CHECK(wrap.heading() > M_PI - 0.05);  // turns the short way, through pi

  options.time_constant = 0.0;
  CHECK_THROWS_AS(HeadingFollower(0.0, options), InputError);
}

}  // namespace
}  // namespace rrbench
