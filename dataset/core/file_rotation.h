#pragma once

#include <Eigen/Core>
#include <string>

namespace rrbench {

/// Rotations read from files (scene_gt.json, scene_camera.json, results files) are often written
/// with few decimals, and bop_toolkit reads them as they are. rrbench keeps a rotation whose
/// deviation (RotationDeviation) is at most kRotationKeptTolerance as written, projects one up to
/// kRotationProjectionLimit onto the nearest rotation (SVD, NearestRotation) and counts it, and
/// rejects the rest: a matrix that far off is not a rotation written with few decimals.
constexpr double kRotationKeptTolerance = 1e-6;
constexpr double kRotationProjectionLimit = 0.05;

/// How far `matrix` is from a rotation: the larger of max |R^T R - I| (entry-wise) and
/// |det R - 1|; +inf when an entry is not finite.
double RotationDeviation(const Eigen::Matrix3d& matrix);

/// A rotation as read from a file.
struct FileRotation {
  Eigen::Matrix3d rotation;  ///< orthonormal within kRotationKeptTolerance, det +1
  bool projected = false;    ///< true when the file's matrix was projected onto it
  double deviation = 0.0;    ///< RotationDeviation of the file's matrix
};

/// The rule above. Throws InputError(`file`, `field`, ...) naming the deviation and determinant
/// for a matrix beyond kRotationProjectionLimit (or not finite).
FileRotation CheckFileRotation(const Eigen::Matrix3d& matrix, const std::string& file, const std::string& field);

}  // namespace rrbench
