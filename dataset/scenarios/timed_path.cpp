#include "dataset/scenarios/timed_path.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"

namespace rrbench {

void MotionLimits::Check(const std::string& source) const {
  if (!(std::isfinite(max_speed) && max_speed > 0.0)) {
    throw InputError(source, "max_speed", "expected a positive speed in m/s (got " + std::to_string(max_speed) + ")");
  }
  if (!(std::isfinite(max_acceleration) && max_acceleration > 0.0)) {
    throw InputError(source, "max_acceleration",
                     "expected a positive acceleration in m/s^2 (got " + std::to_string(max_acceleration) + ")");
  }
}

std::vector<Eigen::Vector3d> SampleCubicSpline(const std::vector<Eigen::Vector3d>& waypoints, bool closed,
                                               int samples_per_segment) {
  const int n = static_cast<int>(waypoints.size());
  const int segments = closed ? n : n - 1;
  std::vector<double> h(segments);
  for (int i = 0; i < segments; ++i) h[i] = (waypoints[(i + 1) % n] - waypoints[i]).norm();
  // Second derivatives M at the knots: h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope differences).
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 3);
  for (int i = 0; i < n; ++i) {
    const bool boundary = !closed && (i == 0 || i == n - 1);
    if (boundary) {
      system(i, i) = 1.0;  // natural spline
      continue;
    }
    const int previous = (i - 1 + n) % n, next = (i + 1) % n;
    const double h_previous = h[(i - 1 + segments) % segments], h_next = h[i % segments];
    system(i, previous) += h_previous;
    system(i, i) += 2.0 * (h_previous + h_next);
    system(i, next) += h_next;
    rhs.row(i) = 6.0 * ((waypoints[next] - waypoints[i]) / h_next - (waypoints[i] - waypoints[previous]) / h_previous).transpose();
  }
  const Eigen::MatrixXd second = system.fullPivLu().solve(rhs);
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % n;
    const Eigen::Vector3d m0 = second.row(i).transpose(), m1 = second.row(j).transpose();
    for (int k = 0; k < samples_per_segment; ++k) {
      const double t = h[i] * k / samples_per_segment;
      const double a = (h[i] - t) / h[i], b = t / h[i];
      samples.push_back(a * waypoints[i] + b * waypoints[j] +
                        ((a * a * a - a) * m0 + (b * b * b - b) * m1) * (h[i] * h[i]) / 6.0);
    }
  }
  if (!closed) samples.push_back(waypoints.back());
  return samples;
}

TimedPath::TimedPath(const std::vector<Eigen::Vector3d>& waypoints, bool closed, const MotionLimits& limits,
                     const Options& options)
    : closed_(closed) {
  // A dense curve, then resampled uniformly in arc length.
  const std::vector<Eigen::Vector3d> dense = SampleCubicSpline(waypoints, closed, 200);
  std::vector<Eigen::Vector3d> curve = dense;
  if (closed) curve.push_back(dense.front());
  std::vector<double> dense_arc(curve.size(), 0.0);
  for (size_t i = 1; i < curve.size(); ++i) dense_arc[i] = dense_arc[i - 1] + (curve[i] - curve[i - 1]).norm();
  const double length = dense_arc.back();
  const int count = std::max(3, static_cast<int>(std::ceil(length / options.arc_step)) + 1);
  size_t segment = 0;
  for (int k = 0; k < count; ++k) {
    const double s = length * k / (count - 1);
    while (segment + 2 < curve.size() && dense_arc[segment + 1] < s) ++segment;
    const double span = dense_arc[segment + 1] - dense_arc[segment];
    const double fraction = span > 0.0 ? std::clamp((s - dense_arc[segment]) / span, 0.0, 1.0) : 0.0;
    points_.push_back(curve[segment] + fraction * (curve[segment + 1] - curve[segment]));
    arc_.push_back(s);
  }
  const int samples = static_cast<int>(points_.size());
  const double ds = length / (samples - 1);
  const double speed_limit = options.margin * limits.max_speed;
  const double acceleration_limit = options.margin * limits.max_acceleration;
  // Curvature from the circle through three neighbours.
  std::vector<double> curvature(samples, 0.0);
  for (int k = 0; k < samples; ++k) {
    int previous = k - 1, next = k + 1;
    if (closed) {
      previous = (k - 1 + samples - 1) % (samples - 1);
      next = (k + 1) % (samples - 1);
    } else if (k == 0 || k == samples - 1) {
      continue;
    }
    const Eigen::Vector3d a = points_[previous] - points_[k], b = points_[next] - points_[k];
    const double denominator = a.norm() * b.norm() * (a - b).norm();
    curvature[k] = denominator > 0.0 ? 2.0 * a.cross(b).norm() / denominator : 0.0;
  }
  std::vector<double> speed(samples);
  for (int k = 0; k < samples; ++k) {
    // Leave a tenth of the acceleration for speeding up and slowing down even in the tightest turn.
    const double lateral_budget = 0.9 * acceleration_limit;
    speed[k] = curvature[k] > 0.0 ? std::min(speed_limit, std::sqrt(lateral_budget / curvature[k])) : speed_limit;
  }
  if (!closed) speed.front() = speed.back() = 0.0;
  auto along_budget = [&](int k, double v) {
    const double lateral = v * v * curvature[k];
    return std::sqrt(std::max(0.0, acceleration_limit * acceleration_limit - lateral * lateral));
  };
  const int passes = closed ? 3 : 1;  // a closed path settles after wrapping around
  for (int pass = 0; pass < passes; ++pass) {
    for (int k = 0; k + 1 < samples; ++k) {
      speed[k + 1] = std::min(speed[k + 1], std::sqrt(speed[k] * speed[k] + 2.0 * along_budget(k, speed[k]) * ds));
    }
    if (closed) speed[0] = std::min(speed[0], speed[samples - 1]);
    for (int k = samples - 1; k > 0; --k) {
      speed[k - 1] = std::min(speed[k - 1], std::sqrt(speed[k] * speed[k] + 2.0 * along_budget(k, speed[k]) * ds));
    }
    if (closed) speed[samples - 1] = std::min(speed[samples - 1], speed[0]);
  }
  speeds_ = speed;
  times_.assign(samples, 0.0);
  for (int k = 1; k < samples; ++k) {
    const double mean_speed = 0.5 * (speed[k - 1] + speed[k]);
    times_[k] = times_[k - 1] + ds / std::max(mean_speed, 1e-6);
  }
}

double TimedPath::WrapTime(double t) const {
  const double duration = Duration();
  if (closed_) {
    t = std::fmod(t, duration);
    return t < 0.0 ? t + duration : t;
  }
  return std::clamp(t, 0.0, duration);
}

Eigen::Vector3d TimedPath::Position(double t) const {
  t = WrapTime(t);
  const size_t upper = std::min<size_t>(
      std::max<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin(), 1), times_.size() - 1);
  const size_t lower = upper - 1;
  // Constant acceleration between samples: s(tau) = v0 tau + a tau^2 / 2 with the two end speeds.
  const double ds = arc_[upper] - arc_[lower];
  const double v0 = speeds_[lower], v1 = speeds_[upper];
  const double acceleration = (v1 * v1 - v0 * v0) / (2.0 * ds);
  const double tau = t - times_[lower];
  const double travelled = std::clamp(v0 * tau + 0.5 * acceleration * tau * tau, 0.0, ds);
  return points_[lower] + (travelled / ds) * (points_[upper] - points_[lower]);
}

Eigen::Vector3d TimedPath::Velocity(double t, double dt) const {
  return (Position(t + dt) - Position(t - dt)) / (2.0 * dt);
}

Eigen::Vector3d TimedPath::Acceleration(double t, double dt) const {
  return (Position(t + dt) - 2.0 * Position(t) + Position(t - dt)) / (dt * dt);
}

}  // namespace rrbench
