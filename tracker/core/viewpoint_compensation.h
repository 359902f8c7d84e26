#pragma once

#include <Eigen/Core>

#include "dataset/core/intrinsics.h"

namespace rrbench {

/// The rotation that turns the optical axis (0, 0, 1) onto the viewing ray through `pixel`
/// (image coordinates, pixel centres at integers: Intrinsics::BackProject), about the axis
/// perpendicular to both (the smallest such rotation; identity at the principal point):
/// an object seen at `pixel` with camera rotation R looks like an object on the axis with
/// rotation ViewpointCompensation(...)^T * R. Template retrieval and detection use it both ways
/// (the paper: "viewpoint compensation is applied to the offline hypotheses").
Eigen::Matrix3d ViewpointCompensation(const Intrinsics& intrinsics, const Eigen::Vector2d& pixel);

}  // namespace rrbench
