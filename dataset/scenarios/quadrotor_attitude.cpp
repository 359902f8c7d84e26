#include "dataset/scenarios/quadrotor_attitude.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"

namespace rrbench {

Eigen::Matrix3d FlatAttitude(const Eigen::Vector3d& acceleration, double heading) {
  const Eigen::Vector3d z = (acceleration + Eigen::Vector3d(0, 0, kGravity)).normalized();
  const Eigen::Vector3d course(std::cos(heading), std::sin(heading), 0.0);
  const Eigen::Vector3d y = z.cross(course).normalized();
  Eigen::Matrix3d world_from_body;
  world_from_body << y.cross(z), y, z;
  return world_from_body;
}

double ThrustAxisRate(const Eigen::Vector3d& acceleration, const Eigen::Vector3d& jerk) {
  const Eigen::Vector3d thrust = acceleration + Eigen::Vector3d(0, 0, kGravity);
  const double force = thrust.norm();
  const Eigen::Vector3d z = thrust / force;
  return (jerk - z.dot(jerk) * z).norm() / force;
}

void HeadingFollower::Options::Check() const {
  if (!(max_yaw_rate > 0.0)) throw InputError("HeadingFollower", "max_yaw_rate", "expected a positive rate");
  if (!(time_constant > 0.0)) throw InputError("HeadingFollower", "time_constant", "expected a positive time");
  if (!(full_speed > 0.0)) throw InputError("HeadingFollower", "full_speed", "expected a positive speed");
}

HeadingFollower::HeadingFollower(double heading, const Options& options) : options_(options), heading_(heading) {
  options_.Check();
}

double HeadingFollower::Step(const Eigen::Vector3d& velocity, double dt) {
  const double speed = velocity.head<2>().norm();
  if (speed > 0.0 && dt > 0.0) {
    const double target = std::atan2(velocity.y(), velocity.x());
    const double error = std::remainder(target - heading_, 2.0 * M_PI);
    const double weight = std::min(1.0, speed / options_.full_speed);
    const double rate = std::clamp(weight * error / options_.time_constant, -options_.max_yaw_rate, options_.max_yaw_rate);
    // A step never overshoots the target.
    const double step = rate * dt;
    heading_ += std::abs(step) > std::abs(error) ? error : step;
  }
  return heading_;
}

}  // namespace rrbench
