#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "dataset/scenarios/timed_path.h"

namespace rrbench {

/// Limits a quadcopter's flight is planned under.
struct FlightLimits {
  MotionLimits motion;            ///< speed (m/s) and magnitude of the acceleration (m/s^2)
  double max_tilt_rate = 6.0;     ///< |d z_B / dt|, the rate at which the thrust axis turns, rad/s
};

/// A closed minimum-snap trajectory through waypoints (Mellinger & Kumar, ICRA 2011; Richter,
/// Bry & Roy, ISRR 2013).
///
/// One polynomial of degree 7 per segment between consecutive waypoints, the last segment back to
/// the first waypoint. With only the positions fixed at the waypoints, the piecewise polynomial
/// that minimises the integral of |snap|^2 for given segment durations is the one whose position
/// and first six derivatives are continuous at every waypoint (the Euler-Lagrange conditions), so
/// the trajectory is solved as that 8N x 8N linear system, and acceleration, jerk and snap are
/// continuous everywhere.
///
/// Time allocation: segment i's duration is proportional to its chord over a cruise speed,
/// min(max_speed, sqrt(0.7 * max_acceleration / kappa)) with kappa the larger curvature of the
/// circles through its end waypoints and their neighbours; then all durations are scaled by the
/// smallest factor (bisection) at which every sample is within `margin` of every limit: speed,
/// acceleration, the level-flight tilt atan(max_acceleration / g), and the thrust axis' rate
/// |j - (z_B . j) z_B| / |a + g e_z|.
class MinSnapTrajectory {
 public:
  struct Options {
    double margin = 0.95;         ///< share of the limits the plan stays within
    int samples_per_segment = 48; ///< feasibility samples per segment
    int bisections = 40;          ///< bisection steps of the time scale
  };

  /// Preconditions: at least 3 waypoints, no two consecutive ones equal (the last and the first
  /// included), limits positive. Throws InputError otherwise.
  MinSnapTrajectory(const std::vector<Eigen::Vector3d>& waypoints, const FlightLimits& limits, const Options& options);
  MinSnapTrajectory(const std::vector<Eigen::Vector3d>& waypoints, const FlightLimits& limits)
      : MinSnapTrajectory(waypoints, limits, Options()) {}

  /// Period of the loop, seconds.
  double Duration() const { return starts_.back(); }
  /// The `order`-th time derivative (0 position, 1 velocity, ..., 4 snap) at time t, wrapped
  /// into [0, Duration()). World frame, metres and seconds.
  Eigen::Vector3d Derivative(double t, int order) const;
  Eigen::Vector3d Position(double t) const { return Derivative(t, 0); }
  Eigen::Vector3d Velocity(double t) const { return Derivative(t, 1); }
  Eigen::Vector3d Acceleration(double t) const { return Derivative(t, 2); }
  Eigen::Vector3d Jerk(double t) const { return Derivative(t, 3); }
  /// Durations of the segments, seconds; segment i runs from waypoint i to waypoint i + 1.
  std::vector<double> SegmentDurations() const;

 private:
  void Solve(const std::vector<double>& durations);
  /// The largest ratio of a sampled value to `margin` times its limit.
  double Load(const FlightLimits& limits, double margin, int samples) const;

  std::vector<Eigen::Vector3d> waypoints_;
  std::vector<double> starts_;                              ///< segment start times, then the period
  std::vector<std::array<Eigen::Vector3d, 8>> coefficients_;  ///< per segment, of tau^k, tau in [0, 1]
};

/// Tilt of the thrust axis from the vertical in level flight at `max_acceleration`:
/// atan(max_acceleration / g), radians. The planner keeps the tilt within this bound.
double LevelFlightTiltBound(double max_acceleration);

}  // namespace rrbench
