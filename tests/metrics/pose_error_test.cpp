#include "metrics/pose_error.h"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "dataset/core/model_info.h"
#include "dataset/core/random.h"

namespace rrbench::metrics {
namespace {

Rigid3d RandomPose(Rng& rng) {
  return Rigid3d(rng.UniformRotation(),
                 Eigen::Vector3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(0.3, 2)));
}

Rigid3d Perturbed(const Rigid3d& pose, Rng& rng, double angle, double shift) {
  const Eigen::Matrix3d delta = AxisAngleRotation(rng.UnitVector(), rng.Uniform(0, angle));
  return Rigid3d(delta * pose.rotation, pose.translation + shift * rng.UnitVector());
}

std::vector<Eigen::Vector3d> RandomCloud(Rng& rng, int count) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    points.emplace_back(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.03, 0.03), rng.Uniform(-0.1, 0.1));
  }
  return points;
}

// A box's points on a grid over its faces, symmetric under the box's 180-degree turns.
std::vector<Eigen::Vector3d> BoxPoints(const Eigen::Vector3d& half_size, int steps) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      for (int k = 0; k <= steps; ++k) {
        const bool on_face = i == 0 || j == 0 || k == 0 || i == steps || j == steps || k == steps;
        if (!on_face) continue;
        points.emplace_back(half_size.x() * (2.0 * i / steps - 1), half_size.y() * (2.0 * j / steps - 1),
                            half_size.z() * (2.0 * k / steps - 1));
      }
    }
  }
  return points;
}

// Rings of `segments` points about z, symmetric under turns by multiples of 2 pi / segments.
std::vector<Eigen::Vector3d> CylinderPoints(double radius, double height, int segments, int rings) {
  std::vector<Eigen::Vector3d> points;
  for (int ring = 0; ring <= rings; ++ring) {
    for (int s = 0; s < segments; ++s) {
      const double angle = 2.0 * M_PI * s / segments;
      points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), height * (ring / double(rings) - 0.5));
    }
  }
  return points;
}

TEST_CASE("ADD(T, T) = 0 and ADD-S(T, T) = 0 for random poses", "[pose_error]") {
  Rng rng(1);
  const ModelPoints model(RandomCloud(rng, 500));
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3d pose = RandomPose(rng);
    const PoseError error = ComputePoseError(model, pose, pose, 0.01);
    REQUIRE(error.add == Approx(0.0).margin(1e-12));
    REQUIRE(error.adds == Approx(0.0).margin(1e-12));
    REQUIRE(error.add_point_recall == 1.0);
    REQUIRE(error.adds_point_recall == 1.0);
    REQUIRE(error.rotation_error == Approx(0.0).margin(1e-6));
    REQUIRE(error.translation_error == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("ADD-S <= ADD, point by point and on average", "[pose_error]") {
  Rng rng(2);
  const ModelPoints model(RandomCloud(rng, 400));
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3d gt = RandomPose(rng);
    const Rigid3d estimate = trial % 2 ? RandomPose(rng) : Perturbed(gt, rng, 0.3, 0.02);
    const PointDistances distances = ComputePointDistances(model, gt, estimate);
    for (size_t i = 0; i < distances.add.size(); ++i) REQUIRE(distances.adds[i] <= distances.add[i]);
    REQUIRE(AddS(model, gt, estimate) <= Add(model, gt, estimate));
  }
}

TEST_CASE("k-d tree ADD-S equals the brute-force scan on random cases", "[pose_error]") {
  Rng rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const std::vector<Eigen::Vector3d> points = RandomCloud(rng, 50 + trial * 7);
    const ModelPoints model(points);
    const Rigid3d gt = RandomPose(rng);
    // Near estimates (the pruned path), far ones, and ones far outside the model.
    const Rigid3d estimate = trial % 3 == 0   ? Perturbed(gt, rng, 0.1, 0.005)
                             : trial % 3 == 1 ? RandomPose(rng)
                                              : Perturbed(gt, rng, 3.0, 2.0);
    REQUIRE(AddS(model, gt, estimate) ==
            Approx(AddSBruteForce(points, gt, estimate)).epsilon(1e-12).margin(1e-14));
  }
}

TEST_CASE("k-d tree ADD-S equals brute force for tiny clouds and repeated points", "[pose_error]") {
  Rng rng(13);
  for (int size : {1, 2, 3, 5, 25, 26, 27, 40}) {
    std::vector<Eigen::Vector3d> points = RandomCloud(rng, size);
    // Repeat some points several times, as meshes do at seams.
    for (int copy = 0; copy < size / 3; ++copy) points.push_back(points[copy % points.size()]);
    for (int copy = 0; copy < 30 && size > 1; ++copy) points.push_back(points[1]);
    const ModelPoints model(points);
    for (int trial = 0; trial < 20; ++trial) {
      const Rigid3d gt = RandomPose(rng);
      const Rigid3d estimate = trial % 2 ? Perturbed(gt, rng, 0.05, 0.002) : Perturbed(gt, rng, 1.0, 0.1);
      REQUIRE(AddS(model, gt, estimate) ==
              Approx(AddSBruteForce(points, gt, estimate)).epsilon(1e-12).margin(1e-14));
    }
  }
}

TEST_CASE("The coherent order visits every point once", "[pose_error]") {
  Rng rng(14);
  const ModelPoints model(RandomCloud(rng, 300));
  std::vector<uint32_t> order = model.CoherentOrder();
  std::sort(order.begin(), order.end());
  for (uint32_t i = 0; i < order.size(); ++i) REQUIRE(order[i] == i);
  REQUIRE(order.size() == 300);
}

TEST_CASE("ADD equals the camera-frame definition", "[pose_error]") {
  Rng rng(4);
  const std::vector<Eigen::Vector3d> points = RandomCloud(rng, 100);
  const ModelPoints model(points);
  const Rigid3d gt = RandomPose(rng), estimate = RandomPose(rng);
  double sum = 0.0;
  for (const auto& x : points) sum += (gt * x - estimate * x).norm();
  const PoseError error = ComputePoseError(model, gt, estimate, 0.05);
  REQUIRE(error.add == Approx(sum / points.size()).epsilon(1e-12));
  REQUIRE(error.translation_error == Approx((gt.translation - estimate.translation).norm()));
  REQUIRE(error.rotation_error == Approx(RotationAngle(gt.rotation, estimate.rotation)));
}

TEST_CASE("ADD-S is unchanged when the estimate is composed with a declared symmetry", "[pose_error]") {
  Rng rng(5);
  SECTION("box: discrete 180-degree symmetries about its axes") {
    const std::vector<Eigen::Vector3d> points = BoxPoints(Eigen::Vector3d(0.04, 0.06, 0.1), 6);
    const ModelPoints model(points);
    ModelInfo info;
    for (const Eigen::Vector3d axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}) {
      info.symmetries_discrete.emplace_back(AxisAngleRotation(axis, M_PI), Eigen::Vector3d::Zero());
    }
    const std::vector<Rigid3d> symmetries = SymmetryTransformations(info, 0.1);
    REQUIRE(symmetries.size() == 4);
    for (int trial = 0; trial < 50; ++trial) {
      const Rigid3d gt = RandomPose(rng);
      const Rigid3d estimate = Perturbed(gt, rng, 0.5, 0.03);
      const double reference = AddS(model, gt, estimate);
      for (const Rigid3d& symmetry : symmetries) {
        REQUIRE(AddS(model, gt, estimate * symmetry) == Approx(reference).epsilon(1e-9).margin(1e-12));
      }
      // ADD, by contrast, sees the symmetry.
      REQUIRE(Add(model, gt, estimate * symmetries[1]) != Approx(Add(model, gt, estimate)));
    }
  }
  SECTION("cylinder: a continuous symmetry about z, sampled at the points' own spacing") {
    const int segments = 36;
    const std::vector<Eigen::Vector3d> points = CylinderPoints(0.03, 0.1, segments, 5);
    const ModelPoints model(points);
    ModelInfo info;
    info.symmetries_continuous.push_back(ContinuousSymmetry{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
    const std::vector<Rigid3d> symmetries = SymmetryTransformations(info, 2.0 * M_PI / segments);
    REQUIRE(symmetries.size() == segments);
    for (int trial = 0; trial < 20; ++trial) {
      const Rigid3d gt = RandomPose(rng);
      const Rigid3d estimate = Perturbed(gt, rng, 0.5, 0.03);
      const double reference = AddS(model, gt, estimate);
      for (const Rigid3d& symmetry : symmetries) {
        REQUIRE(AddS(model, gt, estimate * symmetry) == Approx(reference).epsilon(1e-9).margin(1e-12));
      }
    }
  }
}

TEST_CASE("Point recall counts distances strictly below the threshold", "[pose_error]") {
  REQUIRE(PointRecall({0.0, 0.01, 0.02, 0.03}, 0.02) == 0.5);  // 0.02 itself is not below 0.02
  REQUIRE(PointRecall({}, 1.0) == 0.0);
  // A hand-computed pose: a pure 3 cm shift of points {0, 1 cm, 2 cm on x} along x.
  const ModelPoints model({{0, 0, 0}, {0.01, 0, 0}, {0.02, 0, 0}});
  const Rigid3d gt = Rigid3d::Identity();
  const Rigid3d estimate(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.03, 0, 0));
  const PoseError error = ComputePoseError(model, gt, estimate, 0.015);
  REQUIRE(error.add == Approx(0.03));
  // Nearest estimate points (3, 4, 5 cm) to gt points (0, 1, 2 cm): 3, 2, 1 cm.
  REQUIRE(error.adds == Approx(0.02));
  REQUIRE(error.add_point_recall == 0.0);
  REQUIRE(error.adds_point_recall == Approx(1.0 / 3.0));  // only the 1 cm distance is below 1.5 cm
}

TEST_CASE("A missing estimate is an infinite error with zero recall", "[pose_error]") {
  const PoseError error = MissingEstimateError();
  REQUIRE(std::isinf(error.add));
  REQUIRE(std::isinf(error.adds));
  REQUIRE(error.add_point_recall == 0.0);
  REQUIRE(error.adds_point_recall == 0.0);
}

TEST_CASE("ModelPoints rejects an empty or non-finite cloud", "[pose_error]") {
  REQUIRE_THROWS_AS(ModelPoints({}), std::invalid_argument);
  REQUIRE_THROWS_AS(ModelPoints({{0, 0, std::nan("")}}), std::invalid_argument);
}

}  // namespace
}  // namespace rrbench::metrics
