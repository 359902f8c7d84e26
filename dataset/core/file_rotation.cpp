#include "dataset/core/file_rotation.h"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>

#include "dataset/core/input_error.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

double RotationDeviation(const Eigen::Matrix3d& matrix) {
  if (!matrix.allFinite()) return std::numeric_limits<double>::infinity();
  const double orthogonality = (matrix.transpose() * matrix - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return std::max(orthogonality, std::abs(matrix.determinant() - 1.0));
}

FileRotation CheckFileRotation(const Eigen::Matrix3d& matrix, const std::string& file, const std::string& field) {
  FileRotation result;
  result.deviation = RotationDeviation(matrix);
  if (!(result.deviation <= kRotationProjectionLimit)) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "expected a rotation (off orthonormal or det 1 by %.3g, det %.6g; near-rotations up to %g are "
                  "projected)",
                  result.deviation, matrix.allFinite() ? matrix.determinant() : std::nan(""), kRotationProjectionLimit);
    throw InputError(file, field, text);
  }
  result.projected = result.deviation > kRotationKeptTolerance;
  result.rotation = result.projected ? NearestRotation(matrix) : matrix;
  return result;
}

}  // namespace rrbench
