#include "dataset/core/surface_sampling.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/test_meshes.h"

namespace rrbench {
namespace {

// Which face of the axis-aligned box [origin, origin + size] `point` lies on: 2 * axis for the
// low side, 2 * axis + 1 for the high side, -1 if none within `tolerance`.
int BoxFace(const Eigen::Vector3d& point, const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
            double tolerance) {
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(point[axis] - origin[axis]) <= tolerance) return 2 * axis;
    if (std::abs(point[axis] - (origin[axis] + size[axis])) <= tolerance) return 2 * axis + 1;
  }
  return -1;
}

TEST_CASE("SampleSurface is deterministic in its seed", "[surface_sampling]") {
  const Mesh mesh = testing::PrismMesh(7, 0.05, 0.1);
  const SurfaceSamples first = SampleSurface(mesh, 500, 42);
  const SurfaceSamples again = SampleSurface(mesh, 500, 42);
  const SurfaceSamples other = SampleSurface(mesh, 500, 43);
  REQUIRE(first.points.size() == 500);
  REQUIRE(first.normals.size() == 500);
  CHECK(first.points == again.points);
  CHECK(first.normals == again.normals);
  int equal = 0;
  for (size_t i = 0; i < 500; ++i) equal += first.points[i] == other.points[i] ? 1 : 0;
  CHECK(equal == 0);
  CHECK(SampleSurface(mesh, 0, 42).points.empty());
}

TEST_CASE("SampleSurface points lie on the mesh with their face's outward normal",
          "[surface_sampling]") {
  const Eigen::Vector3d size(0.3, 0.2, 0.1), origin(-0.1, 0.05, 1.0);
  const Mesh box = testing::BoxMesh(size, origin);
  const SurfaceSamples samples = SampleSurface(box, 5000, 7);
  for (size_t i = 0; i < samples.points.size(); ++i) {
    const Eigen::Vector3d& point = samples.points[i];
    INFO("sample " << i << " at " << point.transpose());
    double nearest_plane = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3i& triangle : box.triangles) {
      const Eigen::Vector3d& a = box.vertices[triangle[0]];
      const Eigen::Vector3d normal =
          (box.vertices[triangle[1]] - a).cross(box.vertices[triangle[2]] - a).normalized();
      nearest_plane = std::min(nearest_plane, std::abs(normal.dot(point - a)));
    }
    CHECK(nearest_plane <= 1e-12);
    CHECK(((point - origin).array() >= -1e-12).all());
    CHECK(((point - origin - size).array() <= 1e-12).all());
    const int face = BoxFace(point, origin, size, 1e-12);
    REQUIRE(face >= 0);
    const Eigen::Vector3d outward = (face % 2 == 0 ? -1.0 : 1.0) * Eigen::Vector3d::Unit(face / 2);
    CHECK((samples.normals[i] - outward).norm() < 1e-12);
  }
}

TEST_CASE("SampleSurface draws faces in proportion to their area", "[surface_sampling]") {
  // A flat box: the two large faces hold 1 / 2.2 of the area each, the four sides 0.05 / 2.2.
  const Eigen::Vector3d size(1.0, 1.0, 0.05);
  const Mesh box = testing::BoxMesh(size);
  const int count = 20000;
  const SurfaceSamples samples = SampleSurface(box, count, 1234);
  std::array<int, 6> per_face{};
  for (const Eigen::Vector3d& point : samples.points) {
    const int face = BoxFace(point, Eigen::Vector3d::Zero(), size, 1e-12);
    REQUIRE(face >= 0);
    ++per_face[face];
  }
  const double area = SurfaceArea(box);
  CHECK(area == Approx(2.2).epsilon(1e-12));
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const double face_area = size[(axis + 1) % 3] * size[(axis + 2) % 3];
    const double share = face_area / area;
    const double sigma = std::sqrt(share * (1.0 - share) / count);
    INFO("face " << face << ": " << per_face[face] << " samples, expected share " << share);
    // 3 sigma for the large top face, 4 sigma for each of the six so that the joint check is as
    // strict as one 3 sigma test.
    CHECK(std::abs(per_face[face] / double(count) - share) <= (face == 5 ? 3.0 : 4.0) * sigma);
  }
}

TEST_CASE("SampleSurface never picks a zero-area triangle", "[surface_sampling]") {
  Mesh mesh = testing::BoxMesh({1, 1, 1});
  mesh.vertices.emplace_back(5, 5, 5);
  mesh.triangles.insert(mesh.triangles.begin(), Eigen::Vector3i(8, 8, 8));
  mesh.triangles.emplace_back(0, 1, 1);
  const SurfaceSamples samples = SampleSurface(mesh, 2000, 3);
  for (const Eigen::Vector3d& point : samples.points) {
    CHECK(BoxFace(point, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 1e-12) >= 0);
  }
}

std::vector<Eigen::Vector3d> NumberedPoints(int count) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) points.emplace_back(i, 0.5 * i, -i);
  return points;
}

TEST_CASE("SubsampleVertices keeps all vertices when there are few enough", "[surface_sampling]") {
  const std::vector<Eigen::Vector3d> points = NumberedPoints(10);
  CHECK(SubsampleVertices(points, 10, 1) == points);
  CHECK(SubsampleVertices(points, 1000, 1) == points);
  CHECK(SubsampleVertices({}, 5, 1).empty());
}

TEST_CASE("SubsampleVertices keeps the order, the size and a uniform choice", "[surface_sampling]") {
  const std::vector<Eigen::Vector3d> points = NumberedPoints(20);
  std::array<int, 20> chosen{};
  const int seeds = 2000;
  for (uint64_t seed = 0; seed < seeds; ++seed) {
    const std::vector<Eigen::Vector3d> subset = SubsampleVertices(points, 5, seed);
    REQUIRE(subset.size() == 5);
    for (size_t i = 0; i < subset.size(); ++i) {
      const int index = static_cast<int>(subset[i].x());
      REQUIRE(subset[i] == points[index]);  // an original vertex, unchanged
      if (i > 0) REQUIRE(subset[i].x() > subset[i - 1].x());  // original order, no repeats
      ++chosen[index];
    }
  }
  CHECK(SubsampleVertices(points, 5, 9) == SubsampleVertices(points, 5, 9));
  CHECK(SubsampleVertices(points, 5, 9) != SubsampleVertices(points, 5, 10));
  // Each vertex is kept with probability 5 / 20.
  const double expected = seeds * 0.25, sigma = std::sqrt(seeds * 0.25 * 0.75);
  for (int index = 0; index < 20; ++index) {
    INFO("vertex " << index << " chosen " << chosen[index] << " times");
    CHECK(std::abs(chosen[index] - expected) <= 4.0 * sigma);
  }
  CHECK(SubsampleVertices(points, 0, 1).empty());
}

}  // namespace
}  // namespace rrbench
