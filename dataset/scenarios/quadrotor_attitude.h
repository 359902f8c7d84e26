#pragma once

#include <Eigen/Core>

namespace rrbench {

/// Standard gravity, m/s^2.
constexpr double kGravity = 9.81;

/// A quadcopter's attitude from its flat outputs (Mellinger & Kumar, ICRA 2011): position and yaw.
///
/// The thrust axis z_B is along a + g e_z (a the acceleration, world frame, m/s^2); the body's
/// nose x_B is the heading direction x_C = (cos psi, sin psi, 0) projected onto the plane normal
/// to z_B: y_B = z_B x x_C / |z_B x x_C|, x_B = y_B x z_B. Returns world_from_body, columns x_B,
/// y_B, z_B. Precondition: a + g e_z is neither zero nor horizontal along x_C.
Eigen::Matrix3d FlatAttitude(const Eigen::Vector3d& acceleration, double heading);

/// |d z_B / dt| in rad/s: (j - (z_B . j) z_B) / |a + g e_z|, the body's roll and pitch rate
/// (h_omega of Mellinger & Kumar), from the acceleration and the jerk (m/s^3).
double ThrustAxisRate(const Eigen::Vector3d& acceleration, const Eigen::Vector3d& jerk);

/// The heading a pilot gives the nose: it turns towards the horizontal velocity's direction with
/// a first-order lag, at a bounded yaw rate, and holds still when the drone hovers.
///
/// d psi / dt = clamp(w * wrap(atan2(v_y, v_x) - psi) / time_constant, -max_yaw_rate, max_yaw_rate),
/// w = min(1, |v_xy| / full_speed). Integrated, so the heading is continuous (it never jumps by
/// the wrap-around of atan2) and changes by at most max_yaw_rate * dt in a step dt.
class HeadingFollower {
 public:
  struct Options {
    double max_yaw_rate = 200.0 * 3.14159265358979323846 / 180.0;  ///< rad/s
    double time_constant = 0.15;                                     ///< s
    double full_speed = 1.0;  ///< m/s of horizontal speed from which the velocity fully steers
    void Check() const;  ///< throws InputError unless all are positive
  };

  HeadingFollower(double heading, const Options& options);
  /// Advances by `dt` seconds (>= 0) with the drone's velocity (world, m/s); returns the heading.
  double Step(const Eigen::Vector3d& velocity, double dt);
  double heading() const { return heading_; }

 private:
  Options options_;
  double heading_;
};

}  // namespace rrbench
