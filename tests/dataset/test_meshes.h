#pragma once

#include <cmath>

#include "dataset/core/mesh.h"

namespace rrbench::testing {

/// The axis-aligned box [0, size.x] x [0, size.y] x [0, size.z] shifted by `origin`: 8 vertices,
/// 12 triangles wound counter-clockwise seen from outside.
inline Mesh BoxMesh(const Eigen::Vector3d& size, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  Mesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.push_back(origin + Eigen::Vector3d((i & 1) ? size.x() : 0.0,
                                                     (i & 2) ? size.y() : 0.0,
                                                     (i & 4) ? size.z() : 0.0));
  }
  // Vertex i has x = bit 0, y = bit 1, z = bit 2.
  const int quads[6][4] = {{0, 2, 3, 1},   // z = 0, normal -z
                           {4, 5, 7, 6},   // z = max, +z
                           {0, 1, 5, 4},   // y = 0, -y
                           {2, 6, 7, 3},   // y = max, +y
                           {0, 4, 6, 2},   // x = 0, -x
                           {1, 3, 7, 5}};  // x = max, +x
  for (const auto& quad : quads) {
    mesh.triangles.emplace_back(quad[0], quad[1], quad[2]);
    mesh.triangles.emplace_back(quad[0], quad[2], quad[3]);
  }
  return mesh;
}

/// A regular `sides`-gon prism about the z axis: radius `radius`, z in [0, height]; 2 * sides
/// vertices on two circles (the first at angle 0), caps fan-triangulated, outward winding.
inline Mesh PrismMesh(int sides, double radius, double height) {
  Mesh mesh;
  for (int level = 0; level < 2; ++level) {
    for (int i = 0; i < sides; ++i) {
      const double angle = 2.0 * M_PI * i / sides;
      mesh.vertices.emplace_back(radius * std::cos(angle), radius * std::sin(angle),
                                 level * height);
    }
  }
  for (int i = 0; i < sides; ++i) {
    const int next = (i + 1) % sides;
    mesh.triangles.emplace_back(i, next, sides + next);
    mesh.triangles.emplace_back(i, sides + next, sides + i);
  }
  for (int i = 1; i + 1 < sides; ++i) {
    mesh.triangles.emplace_back(0, i + 1, i);                          // bottom, -z
    mesh.triangles.emplace_back(sides, sides + i, sides + i + 1);      // top, +z
  }
  return mesh;
}

}  // namespace rrbench::testing
