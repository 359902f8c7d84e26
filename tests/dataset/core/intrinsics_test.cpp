#include "dataset/core/intrinsics.h"

#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

Intrinsics MakeIntrinsics() {
  Intrinsics intrinsics;
  intrinsics.fx = 572.4;
  intrinsics.fy = 573.6;
  intrinsics.cx = 325.3;
  intrinsics.cy = 242.0;
  intrinsics.width = 640;
  intrinsics.height = 480;
  return intrinsics;
}

TEST_CASE("Project and BackProject are inverse for random points and pixels", "[intrinsics]") {
  const Intrinsics intrinsics = MakeIntrinsics();
  Rng rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d point_in_cam(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(0.05, 8));
    const Eigen::Vector2d pixel = intrinsics.Project(point_in_cam);
    REQUIRE((intrinsics.BackProject(pixel, point_in_cam.z()) - point_in_cam).norm() < 1e-12);
    const Eigen::Vector2d any_pixel(rng.Uniform(-0.5, 639.5), rng.Uniform(-0.5, 479.5));
    const double depth = rng.Uniform(0.1, 5.0);
    REQUIRE((intrinsics.Project(intrinsics.BackProject(any_pixel, depth)) - any_pixel).norm() < 1e-9);
  }
}

TEST_CASE("Pixel centres sit at integer coordinates", "[intrinsics]") {
  const Intrinsics intrinsics = MakeIntrinsics();
  // The optical axis projects onto the principal point; pixel (c, r)'s ray passes through (c, r).
  CHECK(intrinsics.Project(Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector2d(325.3, 242.0)));
  CHECK(intrinsics.Contains(Eigen::Vector2d(-0.5, -0.5)));
  CHECK_FALSE(intrinsics.Contains(Eigen::Vector2d(-0.51, 0)));
  CHECK(intrinsics.Contains(Eigen::Vector2d(639.49, 479.49)));
  CHECK_FALSE(intrinsics.Contains(Eigen::Vector2d(639.5, 0)));
  // Halving the resolution keeps pixel centres aligned: the centre of the 2x2 block of
  // pixels (0..1, 0..1) at image point (0.5, 0.5) becomes pixel (0, 0).
  const Intrinsics half = intrinsics.Scaled(0.5);
  const Eigen::Vector3d point = intrinsics.BackProject(Eigen::Vector2d(0.5, 0.5), 2.0);
  CHECK((half.Project(point) - Eigen::Vector2d(0.0, 0.0)).norm() < 1e-12);
  CHECK(half.width == 320);
  CHECK(half.height == 240);
}

TEST_CASE("K round trips and bad intrinsics are rejected", "[intrinsics]") {
  const Intrinsics intrinsics = MakeIntrinsics();
  const Intrinsics back = Intrinsics::FromK(intrinsics.K(), 640, 480);
  CHECK(back.fx == intrinsics.fx);
  CHECK(back.cy == intrinsics.cy);
  Eigen::Matrix3d zero_focal = intrinsics.K();
  zero_focal(0, 0) = 0.0;
  CHECK_THROWS_AS(Intrinsics::FromK(zero_focal, 640, 480, "scene_camera.json", "0.cam_K"), InputError);
  CHECK_THROWS_WITH(Intrinsics::FromK(zero_focal, 640, 480, "scene_camera.json", "0.cam_K"),
                    Catch::Contains("scene_camera.json") && Catch::Contains("cam_K") && Catch::Contains("focal"));
  Eigen::Matrix3d skewed = intrinsics.K();
  skewed(0, 1) = 0.5;
  CHECK_THROWS_AS(Intrinsics::FromK(skewed, 640, 480), InputError);
  CHECK_THROWS_AS(Intrinsics::FromK(intrinsics.K(), 0, 480), InputError);
}

}  // namespace
}  // namespace rrbench
