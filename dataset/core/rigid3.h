#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rrbench {

/// A rigid transform `b_from_a`: `x_in_b = rotation * x_in_a + translation`.
///
/// Metres and radians. Names follow the `b_from_a` convention (`cam_from_obj`,
/// `world_from_cam`), so that `c_from_a = c_from_b * b_from_a` reads left to right.
/// The rotation is kept as a matrix; `IsRotation` tells whether it is orthonormal.
struct Rigid3d {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Matrix3d& rotation_in, const Eigen::Vector3d& translation_in)
      : rotation(rotation_in), translation(translation_in) {}

  static Rigid3d Identity() { return Rigid3d(); }
  /// From a homogeneous 4x4 matrix; its last row is ignored.
  static Rigid3d FromMatrix(const Eigen::Matrix4d& matrix);

  /// `a_from_b` for this `b_from_a`.
  Rigid3d Inverse() const;
  Eigen::Matrix4d ToMatrix() const;

  /// `x_in_b` for a point `x_in_a`.
  Eigen::Vector3d operator*(const Eigen::Vector3d& x_in_a) const {
    return rotation * x_in_a + translation;
  }
  /// Composition: `(c_from_b * b_from_a)` is `c_from_a`.
  Rigid3d operator*(const Rigid3d& a_to_this) const {
    return Rigid3d(rotation * a_to_this.rotation, rotation * a_to_this.translation + translation);
  }
};

/// True when `rotation` is orthonormal with determinant +1 within `tolerance`
/// (max absolute entry of R^T R - I, and |det R - 1|).
bool IsRotation(const Eigen::Matrix3d& rotation, double tolerance = 1e-6);

/// The closest rotation to `matrix` in the Frobenius norm (SVD projection, det +1).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& matrix);

/// Angle in radians, in [0, pi], of the rotation `a^T b`.
double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

/// Rotation about the unit `axis` by `angle` radians.
Eigen::Matrix3d AxisAngleRotation(const Eigen::Vector3d& axis, double angle);

}  // namespace rrbench
