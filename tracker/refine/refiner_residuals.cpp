#include "tracker/refine/refiner_residuals.h"

namespace rrbench {

Rigid3d ApplyStep(const Rigid3d& cam_from_obj, const Vector6d& step) {
  const Eigen::Vector3d omega = step.head<3>();
  const double angle = omega.norm();
  Eigen::Matrix3d delta = Eigen::Matrix3d::Identity();
  if (angle > 1e-12) delta = AxisAngleRotation(omega / angle, angle);
  return Rigid3d(cam_from_obj.rotation * delta,
                 cam_from_obj.translation + cam_from_obj.rotation * step.tail<3>());
}

Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Intrinsics& k, const Eigen::Vector3d& point_in_cam) {
  const double inv_z = 1.0 / point_in_cam.z();
  Eigen::Matrix<double, 2, 3> jacobian;
  jacobian << k.fx * inv_z, 0.0, -k.fx * point_in_cam.x() * inv_z * inv_z, 0.0, k.fy * inv_z,
      -k.fy * point_in_cam.y() * inv_z * inv_z;
  return jacobian;
}

double RegionResidual(const Intrinsics& k, const Rigid3d& cam_from_obj,
                      const Eigen::Vector3d& point_in_obj, const Eigen::Vector2d& center_px,
                      const Eigen::Vector2d& normal_px, double target_px, Vector6d* jacobian) {
  const Eigen::Vector3d point_in_cam = cam_from_obj * point_in_obj;
  if (jacobian) {
    // d(point_in_cam) = R (omega x p + v); the image offset along the normal is a . d(point_in_cam).
    const Eigen::Vector3d a = ProjectionJacobian(k, point_in_cam).transpose() * normal_px;
    const Eigen::Vector3d b = cam_from_obj.rotation.transpose() * a;
    *jacobian << point_in_obj.cross(b), b;
  }
  return normal_px.dot(k.Project(point_in_cam) - center_px) - target_px;
}

double DepthResidual(const Rigid3d& obj_from_cam, const Eigen::Vector3d& point_in_obj,
                     const Eigen::Vector3d& normal_in_obj, const Eigen::Vector3d& observed_in_cam,
                     Vector6d* jacobian) {
  // The observed point in the object frame after the step is Exp(-xi) q ~ q - omega x q - v.
  const Eigen::Vector3d observed_in_obj = obj_from_cam * observed_in_cam;
  if (jacobian) *jacobian << observed_in_obj.cross(normal_in_obj), normal_in_obj;
  return normal_in_obj.dot(point_in_obj - observed_in_obj);
}

}  // namespace rrbench
