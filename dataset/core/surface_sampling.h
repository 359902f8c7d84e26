#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dataset/core/mesh.h"

namespace rrbench {

/// Points on a mesh surface with the normal of the triangle each lies on.
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;   ///< object frame, metres
  std::vector<Eigen::Vector3d> normals;  ///< unit, one per point
};

/// `count` points drawn uniformly by area from the mesh surface with the seeded Rng: the same
/// mesh, count and seed give the same points on every machine. Precondition: mesh.Check() passes
/// and the mesh has non-zero area.
SurfaceSamples SampleSurface(const Mesh& mesh, int count, uint64_t seed);

/// At most `count` of the mesh vertices, chosen deterministically: all of them when there are no
/// more than `count`, else a seeded uniform subset in their original order.
std::vector<Eigen::Vector3d> SubsampleVertices(const std::vector<Eigen::Vector3d>& vertices,
                                               int count, uint64_t seed);

}  // namespace rrbench
