#include "dataset/core/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dataset/core/random.h"

namespace rrbench {

SurfaceSamples SampleSurface(const Mesh& mesh, int count, uint64_t seed) {
  std::vector<double> cumulative_area(mesh.triangles.size());
  std::vector<Eigen::Vector3d> face_normals(mesh.triangles.size());
  double total = 0.0;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& triangle = mesh.triangles[i];
    const Eigen::Vector3d cross = (mesh.vertices[triangle[1]] - mesh.vertices[triangle[0]])
                                      .cross(mesh.vertices[triangle[2]] - mesh.vertices[triangle[0]]);
    const double norm = cross.norm();
    face_normals[i] = norm > 0.0 ? Eigen::Vector3d(cross / norm) : Eigen::Vector3d::UnitZ();
    total += 0.5 * norm;
    cumulative_area[i] = total;
  }
  SurfaceSamples samples;
  samples.points.reserve(count);
  samples.normals.reserve(count);
  Rng rng(seed);
  for (int k = 0; k < count; ++k) {
    const double target = rng.Uniform() * total;
    const size_t face = std::min<size_t>(
        std::upper_bound(cumulative_area.begin(), cumulative_area.end(), target) -
            cumulative_area.begin(),
        cumulative_area.size() - 1);
    // Uniform barycentric coordinates by the square-root fold.
    const double r1 = std::sqrt(rng.Uniform());
    const double r2 = rng.Uniform();
    const Eigen::Vector3i& triangle = mesh.triangles[face];
    samples.points.push_back((1.0 - r1) * mesh.vertices[triangle[0]] +
                             r1 * (1.0 - r2) * mesh.vertices[triangle[1]] +
                             r1 * r2 * mesh.vertices[triangle[2]]);
    samples.normals.push_back(face_normals[face]);
  }
  return samples;
}

std::vector<Eigen::Vector3d> SubsampleVertices(const std::vector<Eigen::Vector3d>& vertices,
                                               int count, uint64_t seed) {
  if (static_cast<int>(vertices.size()) <= count) return vertices;
  std::vector<size_t> order(vertices.size());
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  // Partial Fisher-Yates: the first `count` entries become a uniform subset.
  for (int i = 0; i < count; ++i) {
    const size_t j = static_cast<size_t>(rng.UniformInt(i, static_cast<int64_t>(order.size()) - 1));
    std::swap(order[i], order[j]);
  }
  order.resize(count);
  std::sort(order.begin(), order.end());
  std::vector<Eigen::Vector3d> subset;
  subset.reserve(count);
  for (size_t index : order) subset.push_back(vertices[index]);
  return subset;
}

}  // namespace rrbench
