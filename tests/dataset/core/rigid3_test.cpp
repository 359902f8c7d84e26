#include "dataset/core/rigid3.h"

#include <catch2/catch.hpp>

#include "dataset/core/random.h"

namespace rrbench {
namespace {

Rigid3d RandomPose(Rng& rng) {
  return Rigid3d(rng.UniformRotation(),
                 Eigen::Vector3d(rng.Uniform(-2, 2), rng.Uniform(-2, 2), rng.Uniform(0.1, 5)));
}

TEST_CASE("Inverse undoes a transform and inverts twice to itself", "[rigid3]") {
  Rng rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Rigid3d b_from_a = RandomPose(rng);
    const Eigen::Vector3d x_in_a(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    REQUIRE((b_from_a.Inverse() * (b_from_a * x_in_a) - x_in_a).norm() < 1e-12);
    const Rigid3d twice = b_from_a.Inverse().Inverse();
    REQUIRE((twice.ToMatrix() - b_from_a.ToMatrix()).cwiseAbs().maxCoeff() < 1e-12);
    REQUIRE(IsRotation(b_from_a.rotation, 1e-12));
  }
}

TEST_CASE("Composition applies right to left and is associative", "[rigid3]") {
  Rng rng(8);
  for (int trial = 0; trial < 500; ++trial) {
    const Rigid3d b_from_a = RandomPose(rng), c_from_b = RandomPose(rng), d_from_c = RandomPose(rng);
    const Eigen::Vector3d x_in_a(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    const Rigid3d c_from_a = c_from_b * b_from_a;
    REQUIRE((c_from_a * x_in_a - c_from_b * (b_from_a * x_in_a)).norm() < 1e-12);
    REQUIRE(((d_from_c * c_from_b) * b_from_a).ToMatrix().isApprox((d_from_c * (c_from_b * b_from_a)).ToMatrix(), 1e-12));
    REQUIRE((c_from_a.ToMatrix() - c_from_b.ToMatrix() * b_from_a.ToMatrix()).cwiseAbs().maxCoeff() < 1e-12);
    const Rigid3d identity = b_from_a * b_from_a.Inverse();
    REQUIRE((identity.ToMatrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("IsRotation rejects scaled, reflected and skewed matrices", "[rigid3]") {
  Rng rng(9);
  const Eigen::Matrix3d rotation = rng.UniformRotation();
  CHECK(IsRotation(rotation));
  CHECK_FALSE(IsRotation(1.01 * rotation));
  CHECK_FALSE(IsRotation(-rotation));  // det -1
  Eigen::Matrix3d skewed = rotation;
  skewed(0, 1) += 1e-3;
  CHECK_FALSE(IsRotation(skewed, 1e-4));
  CHECK(IsRotation(NearestRotation(skewed), 1e-12));
  CHECK_FALSE(IsRotation(Eigen::Matrix3d::Constant(std::nan(""))));
}

TEST_CASE("RotationAngle measures the relative rotation", "[rigid3]") {
  Rng rng(10);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d a = rng.UniformRotation();
    const double angle = rng.Uniform(0.0, M_PI);
    const Eigen::Matrix3d b = a * AxisAngleRotation(rng.UnitVector(), angle);
    REQUIRE(RotationAngle(a, b) == Approx(angle).margin(1e-6));
  }
}

}  // namespace
}  // namespace rrbench
