#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rrbench {

/// A triangle mesh in the object frame, in metres.
///
/// Per-vertex attributes are either empty or have one entry per vertex. Triangles wind
/// counter-clockwise when seen from outside. Colours are RGB in [0, 1]; the texture, when
/// present, is an 8-bit BGR image (OpenCV's channel order) addressed by `uvs` with v = 0 at the
/// bottom row of the image (the OBJ/PLY convention).
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3d> normals;
  std::vector<Eigen::Vector3d> colors;
  std::vector<Eigen::Vector2d> uvs;
  cv::Mat texture;

  /// Throws InputError naming `source` when the mesh has no triangles, a non-finite vertex,
  /// normal, colour or UV, an index out of range, or an attribute array of the wrong length.
  void Check(const std::string& source) const;
};

/// Area-weighted unit vertex normals; a vertex on no triangle of non-zero area gets (0, 0, 1).
void ComputeVertexNormals(Mesh& mesh);

/// Axis-aligned bounding box of the vertices (empty box for no vertices).
Eigen::AlignedBox3d BoundingBox(const std::vector<Eigen::Vector3d>& points);

/// Sum of the triangle areas in square metres.
double SurfaceArea(const Mesh& mesh);

/// A copy of `mesh` with every vertex (and normal) mapped through `x_in_b = R x_in_a + t`.
Mesh TransformedMesh(const Mesh& mesh, const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& translation);

}  // namespace rrbench
