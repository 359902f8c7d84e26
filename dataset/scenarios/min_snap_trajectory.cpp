#include "dataset/scenarios/min_snap_trajectory.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "dataset/core/input_error.h"
#include "dataset/scenarios/quadrotor_attitude.h"

namespace rrbench {
namespace {

constexpr int kDegree = 7;
constexpr int kCoefficients = kDegree + 1;

// d^order/dtau^order of tau^k, at tau.
double MonomialDerivative(int k, int order, double tau) {
  if (order > k) return 0.0;
  double factor = 1.0;
  for (int i = 0; i < order; ++i) factor *= k - i;
  return factor * std::pow(tau, k - order);
}

}  // namespace

double LevelFlightTiltBound(double max_acceleration) { return std::atan(max_acceleration / kGravity); }

MinSnapTrajectory::MinSnapTrajectory(const std::vector<Eigen::Vector3d>& waypoints, const FlightLimits& limits,
                                     const Options& options)
    : waypoints_(waypoints) {
  limits.motion.Check("MinSnapTrajectory");
  if (!(limits.max_tilt_rate > 0.0)) throw InputError("MinSnapTrajectory", "max_tilt_rate", "expected a positive rate");
  const int n = static_cast<int>(waypoints.size());
  if (n < 3) throw InputError("MinSnapTrajectory", "waypoints", "expected at least 3 waypoints for a closed loop");
  // Curvature at each waypoint: the circle through it and its neighbours (Menger curvature).
  std::vector<double> curvature(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d previous = waypoints[(i + n - 1) % n], current = waypoints[i], next = waypoints[(i + 1) % n];
    if (!((next - current).norm() > 1e-9)) {
      throw InputError("MinSnapTrajectory", "waypoints", "expected no two consecutive waypoints equal");
    }
    const double sides = (current - previous).norm() * (next - current).norm() * (next - previous).norm();
    // A hairpin (back to the previous waypoint) turns on a circle of the chord's size.
    curvature[i] = sides > 1e-12 ? 2.0 * (current - previous).cross(next - current).norm() / sides
                                 : 2.0 / (next - current).norm();
  }
  // Segment durations in proportion to chord / cruise speed, the cruise speed of a segment that
  // of its tighter end's turn under a share of the acceleration; then one factor for the whole
  // loop. Scaling every duration by s leaves the polynomials' shapes (in tau) unchanged and
  // divides speed by s, acceleration by s^2 and jerk by s^3, so the smallest feasible s is found
  // by bisection.
  std::vector<double> durations(n);
  for (int i = 0; i < n; ++i) {
    const double chord = (waypoints[(i + 1) % n] - waypoints[i]).norm();
    const double tightest = std::max(curvature[i], curvature[(i + 1) % n]);
    const double turn_speed = tightest > 0.0 ? std::sqrt(0.7 * limits.motion.max_acceleration / tightest) : 1e9;
    durations[i] = chord / std::min(limits.motion.max_speed, turn_speed);
  }
  auto scaled = [&](double factor) {
    std::vector<double> result = durations;
    for (double& duration : result) duration *= factor;
    return result;
  };
  auto load = [&](double factor) {
    Solve(scaled(factor));
    return Load(limits, options.margin, options.samples_per_segment);
  };
  double low = 1.0, high = 1.0;
  while (load(high) > 1.0) high *= 2.0;
  while (low > 1e-3 && load(low) <= 1.0) low *= 0.5;
  for (int round = 0; round < options.bisections; ++round) {
    const double middle = 0.5 * (low + high);
    (load(middle) <= 1.0 ? high : low) = middle;
  }
  Solve(scaled(high));
}

void MinSnapTrajectory::Solve(const std::vector<double>& durations) {
  const int n = static_cast<int>(waypoints_.size());
  const int size = kCoefficients * n;
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(size, size);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, 3);
  int row = 0;
  for (int i = 0; i < n; ++i) {
    const int next = (i + 1) % n;
    // Positions at both ends of segment i.
    system(row, kCoefficients * i) = 1.0;
    rhs.row(row++) = waypoints_[i].transpose();
    for (int k = 0; k < kCoefficients; ++k) system(row, kCoefficients * i + k) = 1.0;
    rhs.row(row++) = waypoints_[next].transpose();
    // Derivatives 1..6 continuous from segment i into the next one. With tau = (t - start) / T,
    // d^m/dt^m = T^-m d^m/dtau^m; both sides are multiplied by T_i^m for conditioning.
    const double ratio = durations[i] / durations[next];
    for (int order = 1; order < kDegree; ++order) {
      for (int k = 0; k < kCoefficients; ++k) {
        system(row, kCoefficients * i + k) += MonomialDerivative(k, order, 1.0);
        system(row, kCoefficients * next + k) -= std::pow(ratio, order) * MonomialDerivative(k, order, 0.0);
      }
      ++row;
    }
  }
  const Eigen::MatrixXd solution = system.fullPivLu().solve(rhs);
  coefficients_.assign(n, {});
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kCoefficients; ++k) coefficients_[i][k] = solution.row(kCoefficients * i + k).transpose();
  }
  starts_.assign(n + 1, 0.0);
  for (int i = 0; i < n; ++i) starts_[i + 1] = starts_[i] + durations[i];
}

double MinSnapTrajectory::Load(const FlightLimits& limits, double margin, int samples) const {
  const double tilt_bound = margin * LevelFlightTiltBound(limits.motion.max_acceleration);
  double load = 0.0;
  const int n = static_cast<int>(waypoints_.size());
  for (int i = 0; i < n; ++i) {
    for (int s = 0; s <= samples; ++s) {
      const double t = starts_[i] + (starts_[i + 1] - starts_[i]) * s / samples;
      const Eigen::Vector3d velocity = Derivative(t, 1), acceleration = Derivative(t, 2), jerk = Derivative(t, 3);
      const Eigen::Vector3d thrust = acceleration + Eigen::Vector3d(0, 0, kGravity);
      const double tilt = std::atan2(thrust.head<2>().norm(), thrust.z());
      load = std::max({load, velocity.norm() / (margin * limits.motion.max_speed),
                       acceleration.norm() / (margin * limits.motion.max_acceleration), tilt / tilt_bound,
                       ThrustAxisRate(acceleration, jerk) / (margin * limits.max_tilt_rate)});
    }
  }
  return load;
}

Eigen::Vector3d MinSnapTrajectory::Derivative(double t, int order) const {
  const double period = Duration();
  t = std::fmod(t, period);
  if (t < 0.0) t += period;
  const int segment = std::clamp(static_cast<int>(std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin()) - 1, 0,
                                 static_cast<int>(coefficients_.size()) - 1);
  const double duration = starts_[segment + 1] - starts_[segment];
  const double tau = std::clamp((t - starts_[segment]) / duration, 0.0, 1.0);
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  for (int k = order; k < kCoefficients; ++k) value += MonomialDerivative(k, order, tau) * coefficients_[segment][k];
  return value / std::pow(duration, order);
}

std::vector<double> MinSnapTrajectory::SegmentDurations() const {
  std::vector<double> durations;
  for (size_t i = 0; i + 1 < starts_.size(); ++i) durations.push_back(starts_[i + 1] - starts_[i]);
  return durations;
}

}  // namespace rrbench
