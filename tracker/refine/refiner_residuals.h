#pragma once

// The residuals of the PoseRefiner's two terms and their derivatives with respect to a pose
// step, in one place so that the optimiser and the tests share them. A step is
// xi = (omega, v) in the object frame, applied as T <- T * Exp(xi) (ApplyStep).

#include <Eigen/Core>

#include "dataset/core/intrinsics.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// The pose after an object-frame step (rotation vector, translation): T * Exp(step), with the
/// rotation and translation parts applied separately (exact for the rotation, first order in
/// their coupling, which the Gauss-Newton step does not need).
Rigid3d ApplyStep(const Rigid3d& cam_from_obj, const Vector6d& step);

/// Image-plane derivative of the pinhole projection at a camera-frame point (2x3).
Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Intrinsics& k, const Eigen::Vector3d& point_in_cam);

/// Region term: the signed offset, in pixels along the unit image direction `normal_px`, of the
/// projected contour point `point_in_obj` from `center_px`, minus `target_px` (where the colour
/// posteriors put the contour). `jacobian` (optional) receives d residual / d xi.
double RegionResidual(const Intrinsics& k, const Rigid3d& cam_from_obj,
                      const Eigen::Vector3d& point_in_obj, const Eigen::Vector2d& center_px,
                      const Eigen::Vector2d& normal_px, double target_px, Vector6d* jacobian);

/// Depth term: the point-to-plane distance, metres, of the observed point (camera frame) from
/// the model's tangent plane at `point_in_obj` with unit normal `normal_in_obj`, measured in the
/// object frame: n . (p - T^-1 x). It takes T^-1 (`obj_from_cam`), which the optimiser inverts
/// once per step; `jacobian` (optional) receives d residual / d xi of the step on T.
double DepthResidual(const Rigid3d& obj_from_cam, const Eigen::Vector3d& point_in_obj,
                     const Eigen::Vector3d& normal_in_obj, const Eigen::Vector3d& observed_in_cam,
                     Vector6d* jacobian);

}  // namespace rrbench
