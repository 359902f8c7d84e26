#include "dataset/core/model_info.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rrbench {

double ComputeDiameter(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2) return 0.0;
  // Lower bound from the bounding box's extreme points; upper bound per point from the box
  // centre: |p - q| <= |p - c| + |q - c|. Only pairs whose bound reaches the best distance found
  // so far can hold the maximum.
  const Eigen::AlignedBox3d box = BoundingBox(points);
  const Eigen::Vector3d centre = box.center();
  std::vector<std::pair<double, int>> by_radius(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    by_radius[i] = {(points[i] - centre).norm(), static_cast<int>(i)};
  }
  std::sort(by_radius.begin(), by_radius.end(),
            [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  double best_squared = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    auto [low, high] = std::minmax_element(points.begin(), points.end(), [axis](const auto& a, const auto& b) {
      return a[axis] < b[axis];
    });
    best_squared = std::max(best_squared, (*high - *low).squaredNorm());
  }
  for (size_t i = 0; i < by_radius.size(); ++i) {
    const double radius_i = by_radius[i].first;
    if (2.0 * radius_i < std::sqrt(best_squared)) break;  // no later pair can beat it
    const Eigen::Vector3d& p = points[by_radius[i].second];
    for (size_t j = i + 1; j < by_radius.size(); ++j) {
      if (radius_i + by_radius[j].first < std::sqrt(best_squared)) break;
      best_squared = std::max(best_squared, (p - points[by_radius[j].second]).squaredNorm());
    }
  }
  return std::sqrt(best_squared);
}

ModelInfo ComputeModelInfo(const Mesh& mesh) {
  ModelInfo info;
  info.diameter = ComputeDiameter(mesh.vertices);
  const Eigen::AlignedBox3d box = BoundingBox(mesh.vertices);
  if (!box.isEmpty()) {
    info.min = box.min();
    info.size = box.sizes();
  }
  return info;
}

std::vector<Rigid3d> SymmetryTransformations(const ModelInfo& info, double continuous_step) {
  if (!(continuous_step > 0.0) || !std::isfinite(continuous_step)) {
    throw std::invalid_argument("SymmetryTransformations: continuous_step must be finite and > 0, got " +
                                std::to_string(continuous_step));
  }
  std::vector<Rigid3d> discrete = {Rigid3d::Identity()};
  discrete.insert(discrete.end(), info.symmetries_discrete.begin(),
                  info.symmetries_discrete.end());
  std::vector<Rigid3d> continuous;
  for (const ContinuousSymmetry& symmetry : info.symmetries_continuous) {
    // The relative slack keeps a step of exactly 2 pi / N at N samples: 2 pi / (2 pi / N) rounds
    // to just above N for some N (61, 122, 359, ...), and N + 1 samples would miss the N-fold
    // symmetry's own angles.
    const int steps =
        std::max(1, static_cast<int>(std::ceil(2.0 * M_PI / continuous_step * (1.0 - 1e-12))));
    const double step = 2.0 * M_PI / steps;
    for (int i = 0; i < steps; ++i) {
      const Eigen::Matrix3d rotation = AxisAngleRotation(symmetry.axis, i * step);
      continuous.emplace_back(rotation, symmetry.offset - rotation * symmetry.offset);
    }
  }
  if (continuous.empty()) return discrete;
  std::vector<Rigid3d> combined;
  combined.reserve(discrete.size() * continuous.size());
  for (const Rigid3d& d : discrete) {
    for (const Rigid3d& c : continuous) combined.push_back(c * d);
  }
  return combined;
}

}  // namespace rrbench
