#include "dataset/core/rigid3.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace rrbench {

Rigid3d Rigid3d::FromMatrix(const Eigen::Matrix4d& matrix) {
  return Rigid3d(matrix.topLeftCorner<3, 3>(), matrix.topRightCorner<3, 1>());
}

Rigid3d Rigid3d::Inverse() const {
  const Eigen::Matrix3d rotation_inverse = rotation.transpose();
  return Rigid3d(rotation_inverse, -(rotation_inverse * translation));
}

Eigen::Matrix4d Rigid3d::ToMatrix() const {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.topLeftCorner<3, 3>() = rotation;
  matrix.topRightCorner<3, 1>() = translation;
  return matrix;
}

bool IsRotation(const Eigen::Matrix3d& rotation, double tolerance) {
  if (!rotation.allFinite()) return false;
  const double orthogonality =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return orthogonality <= tolerance && std::abs(rotation.determinant() - 1.0) <= tolerance;
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& matrix) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(matrix, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();
  correction(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * correction * svd.matrixV().transpose();
}

double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double cosine = ((a.transpose() * b).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(cosine, -1.0, 1.0));
}

Eigen::Matrix3d AxisAngleRotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace rrbench
