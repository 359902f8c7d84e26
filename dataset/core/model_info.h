#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "dataset/core/mesh.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

/// A continuous rotational symmetry: rotating the object by any angle about `axis` (unit, object
/// frame) through the point `offset` (metres) maps it onto itself.
struct ContinuousSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

/// What BOP's models_info.json says of one object, in metres.
struct ModelInfo {
  double diameter = 0.0;                          ///< largest vertex-to-vertex distance
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< bounding-box corner
  Eigen::Vector3d size = Eigen::Vector3d::Zero(); ///< bounding-box extent
  /// `obj_from_obj` transforms that map the object onto itself (the identity not listed).
  std::vector<Rigid3d> symmetries_discrete;
  std::vector<ContinuousSymmetry> symmetries_continuous;
  /// The diameter exactly as models_info.json writes it (millimetres), set by ReadModelsInfo:
  /// the evaluation measures in the files' millimetres, as bop_toolkit does.
  std::optional<double> file_diameter_mm;
};

/// The largest distance between two of `points`, exactly (the value bop_toolkit's
/// `calc_pts_diameter` gives), in the points' unit. Candidates are pruned with a bounding sphere
/// before the pairwise scan, so large meshes stay fast; the result is still the exact maximum.
double ComputeDiameter(const std::vector<Eigen::Vector3d>& points);

/// Diameter and bounding box of the mesh's vertices; no symmetries.
ModelInfo ComputeModelInfo(const Mesh& mesh);

/// Every symmetry transform of the object, the identity first: the identity and the discrete
/// symmetries, each combined with the continuous ones sampled at equal angles no more than
/// `continuous_step` radians apart. As bop_toolkit's `get_symmetry_transformations`, except that
/// the step is an angle and the identity is kept when there are continuous symmetries. A step of
/// 2 pi / N gives exactly N samples (the step is allowed a relative 1e-12 of rounding), so there
/// are (1 + discrete count) * sum over continuous symmetries of ceil(2 pi / step) transforms.
/// Precondition: continuous_step > 0 and finite (std::invalid_argument otherwise).
std::vector<Rigid3d> SymmetryTransformations(const ModelInfo& info, double continuous_step);

}  // namespace rrbench
