#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "dataset/core/rigid3.h"

namespace rrbench::metrics {

/// The points of one object model (object frame, metres) with a k-d tree over them, built once
/// and shared by every pose the object is evaluated at. Cheap to copy (the tree is shared).
class ModelPoints {
 public:
  /// Precondition: `points` is not empty and every coordinate is finite (throws
  /// std::invalid_argument otherwise).
  explicit ModelPoints(std::vector<Eigen::Vector3d> points);

  const std::vector<Eigen::Vector3d>& points() const { return *points_; }
  size_t size() const { return points_->size(); }
  /// Every point index once, ordered so that consecutive points are close (a Z-order curve).
  const std::vector<uint32_t>& CoherentOrder() const;

  /// Squared distance from `query` (object frame) to the nearest model point, and that point's
  /// index in `nearest` when given. `bound_squared` must be the squared distance from `query` to
  /// some model point (or +inf): the search only visits cells that could hold a closer one.
  double NearestSquaredDistance(const Eigen::Vector3d& query,
                                double bound_squared = std::numeric_limits<double>::infinity(),
                                uint32_t* nearest = nullptr) const;

  /// Squared distance from `query` to the nearest model point, for a query known to lie at
  /// distance sqrt(`start_squared`) from model point `start`. Checks the precomputed
  /// neighbours of `start` first; when the best distance r found satisfies
  /// r + |query - start| <= the radius those neighbours cover, no other point can be closer
  /// (triangle inequality) and the k-d tree is skipped. Exact either way.
  double NearestSquaredDistanceFrom(const Eigen::Vector3d& query, uint32_t start, double start_squared,
                                    uint32_t* nearest) const;

 private:
  struct Index;
  std::shared_ptr<const std::vector<Eigen::Vector3d>> points_;
  std::shared_ptr<const Index> index_;
};

/// Per-point distances between the model posed by the ground truth and by the estimate, both
/// `cam_from_obj` in metres. `add[i]` = |gt * x_i - estimate * x_i| (corresponding points);
/// `adds[i]` = min_j |gt * x_i - estimate * x_j|: for each ground-truth-posed point the nearest
/// estimate-posed point, the direction of bop_toolkit's `adi`. adds[i] <= add[i] always.
struct PointDistances {
  std::vector<double> add;
  std::vector<double> adds;
};
PointDistances ComputePointDistances(const ModelPoints& model, const Rigid3d& gt_cam_from_obj,
                                     const Rigid3d& estimate_cam_from_obj);

/// ADD in metres: mean of the corresponding-point distances (bop_toolkit `add`).
double Add(const ModelPoints& model, const Rigid3d& gt_cam_from_obj,
           const Rigid3d& estimate_cam_from_obj);
/// ADD-S in metres through the k-d tree (bop_toolkit `adi`).
double AddS(const ModelPoints& model, const Rigid3d& gt_cam_from_obj,
            const Rigid3d& estimate_cam_from_obj);
/// ADD-S in metres by the O(n^2) scan over all pairs, as bop_toolkit computes it; the reference
/// the k-d tree is tested against.
double AddSBruteForce(const std::vector<Eigen::Vector3d>& points, const Rigid3d& gt_cam_from_obj,
                      const Rigid3d& estimate_cam_from_obj);

/// Share in [0, 1] of `distances` strictly below `threshold` (metres): the point-level AR.
/// An empty list gives 0.
double PointRecall(const std::vector<double>& distances, double threshold);

/// Everything the scoring stage needs of one (ground truth, estimate) pair.
struct PoseError {
  double add = 0.0;                ///< metres
  double adds = 0.0;               ///< metres
  double add_point_recall = 0.0;   ///< share of points with ADD distance < point_threshold
  double adds_point_recall = 0.0;  ///< share of points with ADD-S distance < point_threshold
  double rotation_error = 0.0;     ///< radians, angle of R_gt^T R_estimate, in [0, pi]
  double translation_error = 0.0;  ///< metres, |t_gt - t_estimate|
};

/// The error of a frame without an estimate: infinite distances, zero point recall.
PoseError MissingEstimateError();

/// All errors of one pose. `point_threshold` in metres (0.1 d for the paper's event metrics).
/// Preconditions: both rotations orthonormal, all values finite.
PoseError ComputePoseError(const ModelPoints& model, const Rigid3d& gt_cam_from_obj,
                           const Rigid3d& estimate_cam_from_obj, double point_threshold);

}  // namespace rrbench::metrics
