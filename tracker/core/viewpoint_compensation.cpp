#include "tracker/core/viewpoint_compensation.h"

#include <Eigen/Geometry>

namespace rrbench {

Eigen::Matrix3d ViewpointCompensation(const Intrinsics& intrinsics, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d ray = intrinsics.BackProject(pixel, 1.0).normalized();
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), ray).toRotationMatrix();
}

}  // namespace rrbench
