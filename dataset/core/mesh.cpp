#include "dataset/core/mesh.h"

#include <cmath>

#include "dataset/core/input_error.h"

namespace rrbench {

void Mesh::Check(const std::string& source) const {
  if (vertices.empty() || triangles.empty()) {
    throw InputError(source, "faces", "expected a mesh with at least one triangle");
  }
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      throw InputError(source, "vertex " + std::to_string(i), "expected finite coordinates");
    }
  }
  const int vertex_count = static_cast<int>(vertices.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    const Eigen::Vector3i& triangle = triangles[i];
    if (triangle.minCoeff() < 0 || triangle.maxCoeff() >= vertex_count) {
      throw InputError(source, "face " + std::to_string(i),
                       "expected vertex indices in [0, " + std::to_string(vertex_count) + ")");
    }
  }
  auto check_size = [&](size_t size, const char* name) {
    if (size != 0 && size != vertices.size()) {
      throw InputError(source, name, "expected one entry per vertex (" +
                                         std::to_string(vertices.size()) + "), got " +
                                         std::to_string(size));
    }
  };
  check_size(normals.size(), "normals");
  check_size(colors.size(), "colors");
  check_size(uvs.size(), "uvs");
  auto check_finite = [&](const auto& values, const char* name) {
    for (size_t i = 0; i < values.size(); ++i) {
      if (!values[i].allFinite()) {
        throw InputError(source, std::string(name) + " " + std::to_string(i), "expected finite values");
      }
    }
  };
  check_finite(normals, "normal");
  check_finite(colors, "color");
  check_finite(uvs, "uv");
  if (!texture.empty() && texture.type() != CV_8UC3) {
    throw InputError(source, "texture", "expected an 8-bit 3-channel image");
  }
  if (!texture.empty() && uvs.empty()) {
    throw InputError(source, "uvs", "expected texture coordinates for a textured mesh");
  }
}

void ComputeVertexNormals(Mesh& mesh) {
  std::vector<Eigen::Vector3d> sums(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[triangle[0]];
    const Eigen::Vector3d& b = mesh.vertices[triangle[1]];
    const Eigen::Vector3d& c = mesh.vertices[triangle[2]];
    const Eigen::Vector3d area_weighted = (b - a).cross(c - a);  // |.| = 2 * area
    for (int k = 0; k < 3; ++k) sums[triangle[k]] += area_weighted;
  }
  mesh.normals.resize(mesh.vertices.size());
  for (size_t i = 0; i < sums.size(); ++i) {
    const double norm = sums[i].norm();
    mesh.normals[i] = norm > 0.0 ? Eigen::Vector3d(sums[i] / norm) : Eigen::Vector3d::UnitZ();
  }
}

Eigen::AlignedBox3d BoundingBox(const std::vector<Eigen::Vector3d>& points) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& point : points) box.extend(point);
  return box;
}

double SurfaceArea(const Mesh& mesh) {
  double area = 0.0;
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[triangle[0]];
    area += 0.5 * (mesh.vertices[triangle[1]] - a).cross(mesh.vertices[triangle[2]] - a).norm();
  }
  return area;
}

Mesh TransformedMesh(const Mesh& mesh, const Eigen::Matrix3d& rotation,
                     const Eigen::Vector3d& translation) {
  Mesh transformed = mesh;
  for (Eigen::Vector3d& vertex : transformed.vertices) vertex = rotation * vertex + translation;
  for (Eigen::Vector3d& normal : transformed.normals) normal = rotation * normal;
  return transformed;
}

}  // namespace rrbench
