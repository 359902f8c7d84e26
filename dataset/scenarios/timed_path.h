#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace rrbench {

/// Speed and acceleration limits of a path follower, m/s and m/s^2.
struct MotionLimits {
  double max_speed = 7.0;
  double max_acceleration = 15.0;  ///< magnitude of the whole acceleration (along and across the path)

  /// Throws InputError (naming `source`) unless both are finite and positive.
  void Check(const std::string& source = "") const;
};

/// A curve through waypoints, timed so that it respects MotionLimits.
///
/// The curve is a C2 cubic spline through the waypoints, parametrised by chord length (periodic
/// when `closed`). Along its arc length a speed profile is computed with a forward and a backward
/// pass under the friction circle |a_along|^2 + (v^2 kappa)^2 <= (margin * max_acceleration)^2
/// and v <= margin * max_speed, so that the sampled motion stays inside the limits. An open path
/// starts and ends at rest; a closed one repeats with period `Duration()`.
class TimedPath {
 public:
  struct Options {
    double arc_step = 0.002;  ///< metres between profile samples
    double margin = 0.95;    ///< share of the limits the profile plans to
  };

  /// Preconditions: at least 2 waypoints (3 when closed), no two consecutive ones equal.
  TimedPath(const std::vector<Eigen::Vector3d>& waypoints, bool closed, const MotionLimits& limits,
            const Options& options);
  TimedPath(const std::vector<Eigen::Vector3d>& waypoints, bool closed, const MotionLimits& limits)
      : TimedPath(waypoints, closed, limits, Options()) {}

  double Duration() const { return times_.back(); }
  double Length() const { return arc_.back(); }
  /// Position at time t (clamped to [0, Duration()] when open, wrapped when closed).
  Eigen::Vector3d Position(double t) const;
  /// Velocity and acceleration by central differences of Position over `dt`.
  Eigen::Vector3d Velocity(double t, double dt = 1e-3) const;
  Eigen::Vector3d Acceleration(double t, double dt = 1e-3) const;

 private:
  double WrapTime(double t) const;
  bool closed_;
  std::vector<Eigen::Vector3d> points_;  ///< samples every arc_step along the curve
  std::vector<double> arc_;              ///< arc length at each sample
  std::vector<double> times_;            ///< time at each sample
  std::vector<double> speeds_;           ///< planned speed at each sample
};

/// Samples of a natural (open) or periodic (closed) C2 cubic spline through `waypoints`,
/// parametrised by chord length, `samples_per_segment` per segment (the last waypoint included
/// when open).
std::vector<Eigen::Vector3d> SampleCubicSpline(const std::vector<Eigen::Vector3d>& waypoints, bool closed,
                                               int samples_per_segment);

}  // namespace rrbench
