#include "dataset/core/model_info.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/random.h"
#include "dataset/test_meshes.h"

namespace rrbench {
namespace {

double BruteForceDiameter(const std::vector<Eigen::Vector3d>& points) {
  double best_squared = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t j = i + 1; j < points.size(); ++j) {
      best_squared = std::max(best_squared, (points[i] - points[j]).squaredNorm());
    }
  }
  return std::sqrt(best_squared);
}

// Random clouds of the shapes that stress the pruning: ties on a sphere, a long thin rod,
// duplicates, a grid with many equal distances, collinear points, tiny clouds.
std::vector<Eigen::Vector3d> RandomCloud(Rng& rng, int shape, int count) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d offset(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
  for (int i = 0; i < count; ++i) {
    switch (shape) {
      case 0:  // uniform cube
        points.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
        break;
      case 1:  // sphere surface: every point nearly as far from the centre as the diameter's ends
        points.push_back(0.3 * rng.UnitVector());
        break;
      case 2:  // elongated
        points.emplace_back(rng.Uniform(0, 10), rng.Uniform(-0.01, 0.01), rng.Normal(0, 0.01));
        break;
      case 3:  // each point three times
        if (i % 3 == 0) {
          points.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-2, 2), rng.Uniform(-3, 3));
        } else {
          points.push_back(points.back());
        }
        break;
      case 4:  // grid: many pairs at exactly the maximum distance
        points.emplace_back(rng.UniformInt(0, 3), rng.UniformInt(0, 3), rng.UniformInt(0, 3));
        break;
      case 5:  // collinear
        points.push_back(rng.Uniform(-1, 1) * Eigen::Vector3d(1, 2, 3));
        break;
      default:  // all the same point
        points.emplace_back(0.5, 0.25, 0.125);
        break;
    }
  }
  for (Eigen::Vector3d& point : points) point += offset;
  return points;
}

TEST_CASE("ComputeDiameter equals the brute-force maximum on random clouds", "[model_info]") {
  Rng rng(31);
  for (int shape = 0; shape <= 6; ++shape) {
    for (int count : {2, 3, 5, 17, 100, 400}) {
      for (int trial = 0; trial < 4; ++trial) {
        const std::vector<Eigen::Vector3d> points = RandomCloud(rng, shape, count);
        const double brute_force = BruteForceDiameter(points);
        INFO("shape " << shape << ", " << count << " points, trial " << trial);
        CHECK(std::abs(ComputeDiameter(points) - brute_force) <= 1e-12 * std::max(1.0, brute_force));
      }
    }
  }
  CHECK(ComputeDiameter({}) == 0.0);
  CHECK(ComputeDiameter({Eigen::Vector3d(1, 2, 3)}) == 0.0);
  CHECK(ComputeDiameter({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 4, 0)}) == 5.0);
}

TEST_CASE("ComputeModelInfo gives the bounding box and diameter, no symmetries", "[model_info]") {
  const Eigen::Vector3d size(0.1, 0.2, 0.3), origin(-0.05, 0.01, 0.2);
  const ModelInfo info = ComputeModelInfo(testing::BoxMesh(size, origin));
  CHECK((info.min - origin).norm() < 1e-15);
  CHECK((info.size - size).norm() < 1e-15);
  CHECK(info.diameter == Approx(size.norm()).epsilon(1e-14));
  CHECK(info.symmetries_discrete.empty());
  CHECK(info.symmetries_continuous.empty());
}

// Whether `transform` maps every vertex of `mesh` to within `tolerance` of some vertex.
bool MapsVerticesOntoVertices(const Rigid3d& transform, const Mesh& mesh, double tolerance) {
  for (const Eigen::Vector3d& vertex : mesh.vertices) {
    const Eigen::Vector3d image = transform * vertex;
    bool found = false;
    for (const Eigen::Vector3d& other : mesh.vertices) found = found || (image - other).norm() <= tolerance;
    if (!found) return false;
  }
  return true;
}

bool IsIdentity(const Rigid3d& transform) {
  return (transform.ToMatrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() == 0.0;
}

// obj_from_obj rotating by `angle` about `axis` through `point`.
Rigid3d RotationAbout(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& point) {
  const Eigen::Matrix3d rotation = AxisAngleRotation(axis, angle);
  return Rigid3d(rotation, point - rotation * point);
}

TEST_CASE("A box's three discrete symmetries map its vertices onto its vertices", "[model_info]") {
  const Eigen::Vector3d size(0.1, 0.2, 0.3);
  for (const Eigen::Vector3d& origin : {Eigen::Vector3d(-size / 2), Eigen::Vector3d(0.02, -0.3, 0.1)}) {
    const Mesh box = testing::BoxMesh(size, origin);
    const Eigen::Vector3d centre = origin + size / 2;
    ModelInfo info = ComputeModelInfo(box);
    for (int axis = 0; axis < 3; ++axis) {
      info.symmetries_discrete.push_back(RotationAbout(Eigen::Vector3d::Unit(axis), M_PI, centre));
    }
    const std::vector<Rigid3d> transforms = SymmetryTransformations(info, 0.1);
    REQUIRE(transforms.size() == 4);  // identity + 3 discrete, no continuous
    CHECK(IsIdentity(transforms[0]));
    for (size_t i = 0; i < transforms.size(); ++i) {
      INFO("transform " << i);
      CHECK(IsRotation(transforms[i].rotation, 1e-12));
      CHECK(MapsVerticesOntoVertices(transforms[i], box, 1e-9));
      for (size_t j = 0; j < i; ++j) {
        CHECK((transforms[i].ToMatrix() - transforms[j].ToMatrix()).norm() > 0.5);
      }
    }
    // A rotation that is not a symmetry of this box fails the same check.
    CHECK_FALSE(MapsVerticesOntoVertices(RotationAbout(Eigen::Vector3d::UnitZ(), M_PI / 2, centre), box, 1e-9));
  }
}

TEST_CASE("Continuous symmetries sampled at 2 pi / N map an N-gon prism onto itself",
          "[model_info]") {
  for (int sides : {3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 61}) {
    INFO(sides << " sides");
    const Eigen::Vector3d shift(0.01, -0.02, 0.005);
    const Mesh prism = TransformedMesh(testing::PrismMesh(sides, 0.05, 0.1),
                                       Eigen::Matrix3d::Identity(), shift);
    ModelInfo info = ComputeModelInfo(prism);
    info.symmetries_continuous.push_back({Eigen::Vector3d::UnitZ(), shift});
    const std::vector<Rigid3d> transforms = SymmetryTransformations(info, 2.0 * M_PI / sides);
    REQUIRE(transforms.size() == static_cast<size_t>(sides));
    CHECK(IsIdentity(transforms[0]));
    for (size_t i = 0; i < transforms.size(); ++i) {
      INFO("transform " << i);
      CHECK(MapsVerticesOntoVertices(transforms[i], prism, 1e-9));
    }

    // Adding the flip about x through the prism's centre doubles the set.
    const Eigen::Vector3d centre = shift + Eigen::Vector3d(0, 0, 0.05);
    info.symmetries_discrete.push_back(RotationAbout(Eigen::Vector3d::UnitX(), M_PI, centre));
    const std::vector<Rigid3d> combined = SymmetryTransformations(info, 2.0 * M_PI / sides);
    REQUIRE(combined.size() == static_cast<size_t>(2 * sides));
    CHECK(IsIdentity(combined[0]));
    for (size_t i = 0; i < combined.size(); ++i) {
      INFO("combined transform " << i);
      CHECK(MapsVerticesOntoVertices(combined[i], prism, 1e-9));
    }
  }
}

TEST_CASE("SymmetryTransformations gives (1 + discrete) x ceil(2 pi / step) transforms",
          "[model_info]") {
  ModelInfo info;
  CHECK(SymmetryTransformations(info, 0.1).size() == 1);
  info.symmetries_discrete.push_back(RotationAbout(Eigen::Vector3d::UnitX(), M_PI, Eigen::Vector3d::Zero()));
  CHECK(SymmetryTransformations(info, 0.1).size() == 2);
  info.symmetries_continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
  // A step that does not divide the circle: 7 samples 2 pi / 7 < 1 radian apart.
  const std::vector<Rigid3d> transforms = SymmetryTransformations(info, 1.0);
  REQUIRE(transforms.size() == 2 * 7);
  for (int i = 1; i < 7; ++i) {
    CHECK(RotationAngle(transforms[i - 1].rotation, transforms[i].rotation) <= 1.0);
    CHECK(RotationAngle(transforms[i - 1].rotation, transforms[i].rotation) ==
          Approx(2.0 * M_PI / 7.0).epsilon(1e-12));
  }
  // A step of exactly 2 pi / N gives N samples, whatever the rounding of 2 pi / step.
  info.symmetries_discrete.clear();
  for (int sides = 1; sides <= 400; ++sides) {
    INFO(sides << " steps");
    CHECK(SymmetryTransformations(info, 2.0 * M_PI / sides).size() == static_cast<size_t>(sides));
  }
  CHECK_THROWS_AS(SymmetryTransformations(info, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(SymmetryTransformations(info, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(SymmetryTransformations(info, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace rrbench
