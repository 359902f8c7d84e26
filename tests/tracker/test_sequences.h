#pragma once

// Test sequences shared by the tracker tests: an object that moves slowly, vanishes and comes
// back, and the ADD-S error the recovery criterion uses.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "dataset/core/random.h"
#include "tracker/synthetic_scene.h"

namespace rrbench::testing {

/// ADD-S (mean closest-point distance), metres: the symmetric-aware error the recovery
/// criterion uses.
inline double AddS(const std::vector<Eigen::Vector3d>& points, const Rigid3d& estimate, const Rigid3d& truth) {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d e = estimate * p;
    double best = 1e30;
    for (const Eigen::Vector3d& q : points) best = std::min(best, (e - truth * q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / points.size();
}

/// Rendered views and whether the object is in view in each.
struct Sequence {
  std::vector<TestView> views;
  std::vector<bool> visible;
};

/// A sequence in which the object moves slowly, leaves the view for `absent` frames and comes
/// back elsewhere, turned by `turn_deg` degrees; `focal` (pixels, 320 x 240 images) sets its
/// size: about 120 px across at the default, 60 px at 260 (the benchmark's targets are 25-60).
inline Sequence VanishAndReappear(const TestAsset& asset, int before, int absent, int after,
                                  double turn_deg = 40.0,
                                  const Eigen::Vector3d& reappear_at = Eigen::Vector3d(0.04, -0.02, 0.5),
                                  double focal = 520.0) {
  TestScene scene(asset);
  const Intrinsics camera = TestIntrinsics(320, 240, focal);
  SensorModel tof;
  tof.kind = SensorModel::Kind::kTof;
  Rng rng(31);
  Rigid3d pose(rng.UniformRotation(), Eigen::Vector3d(-0.02, 0.0, 0.45));
  Sequence sequence;
  int frame = 0;
  auto add = [&](const Rigid3d& shown, bool visible) {
    sequence.views.push_back(scene.Render(shown, camera, tof, frame++));
    sequence.visible.push_back(visible);
  };
  for (int i = 0; i <= before; ++i) {
    add(pose, true);
    pose = Rigid3d(pose.rotation * AxisAngleRotation(Eigen::Vector3d::UnitY(), 2.0 * M_PI / 180.0),
                   pose.translation + Eigen::Vector3d(0.003, 0.001, 0.0));
  }
  const Rigid3d away(pose.rotation, Eigen::Vector3d(1.5, 0.0, 0.45));  // far out of view
  for (int i = 0; i < absent; ++i) add(away, false);
  pose = Rigid3d(pose.rotation * AxisAngleRotation(Eigen::Vector3d::UnitX(), turn_deg * M_PI / 180.0),
                 reappear_at);
  for (int i = 0; i < after; ++i) {
    add(pose, true);
    pose = Rigid3d(pose.rotation, pose.translation + Eigen::Vector3d(-0.001, 0.0, 0.0));
  }
  return sequence;
}

}  // namespace rrbench::testing
