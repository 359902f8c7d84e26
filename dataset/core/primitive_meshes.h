#pragma once

#include <Eigen/Core>

#include "dataset/core/mesh.h"

namespace rrbench {

/// Procedural meshes in the object frame (metres), centred on the origin, with outward
/// counter-clockwise triangles, unit normals and UVs. Used by tests, benchmarks and scenarios.

/// An axis-aligned box of edge lengths `size` (x, y, z); 24 vertices (flat faces), 12 triangles.
/// Each face maps the whole UV square [0, 1]^2. Precondition: all sizes > 0.
Mesh MakeBox(const Eigen::Vector3d& size);

/// A UV sphere of `radius` with `slices` segments around z and `stacks` segments from pole to
/// pole (smooth normals; u along longitude, v from the south pole 0 to the north pole 1).
/// Preconditions: radius > 0, slices >= 3, stacks >= 2.
Mesh MakeUvSphere(double radius, int slices = 32, int stacks = 16);

/// A closed cylinder of `radius` and `height` with its axis along z (side with smooth normals,
/// flat caps). Preconditions: radius, height > 0, slices >= 3.
Mesh MakeCylinder(double radius, double height, int slices = 32);

/// A rectangle of `size_x` by `size_y` in the plane z = 0, facing +z, split into
/// `cells` x `cells` quads (two triangles each). UV (0, 0) at (-x, -y).
Mesh MakePlane(double size_x, double size_y, int cells = 1);

}  // namespace rrbench
