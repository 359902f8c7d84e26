#include "tracker/core/viewpoint_compensation.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/random.h"
#include "dataset/core/rigid3.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

TEST_CASE("ViewpointCompensation turns the optical axis onto the pixel's ray", "[viewpoint_compensation]") {
  const Intrinsics k = testing::TestIntrinsics(320, 240, 300.0);
  CHECK(ViewpointCompensation(k, {k.cx, k.cy}).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d pixel(rng.Uniform(-50.0, 370.0), rng.Uniform(-50.0, 290.0));
    const Eigen::Matrix3d r = ViewpointCompensation(k, pixel);
    CHECK(IsRotation(r, 1e-9));
    // The ray's points project back onto the pixel.
    const Eigen::Vector2d projected = k.Project(r * Eigen::Vector3d(0, 0, 0.7));
    CHECK((projected - pixel).norm() < 1e-9);
    // The smallest rotation: its axis is perpendicular to the optical axis.
    const Eigen::AngleAxisd axis_angle(r);
    if (axis_angle.angle() > 1e-9) CHECK(std::abs(axis_angle.axis().z()) < 1e-9);
  }
}

}  // namespace
}  // namespace rrbench
