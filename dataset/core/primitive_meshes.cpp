#include "dataset/core/primitive_meshes.h"

#include <cmath>

namespace rrbench {
namespace {

void AddQuad(Mesh& mesh, const Eigen::Vector3d& corner, const Eigen::Vector3d& edge_u,
             const Eigen::Vector3d& edge_v) {
  const int base = static_cast<int>(mesh.vertices.size());
  const Eigen::Vector3d normal = edge_u.cross(edge_v).normalized();
  const Eigen::Vector2d uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const Eigen::Vector2d& t : uv) {
    mesh.vertices.push_back(corner + t.x() * edge_u + t.y() * edge_v);
    mesh.normals.push_back(normal);
    mesh.uvs.push_back(t);
  }
  mesh.triangles.emplace_back(base, base + 1, base + 2);
  mesh.triangles.emplace_back(base, base + 2, base + 3);
}

}  // namespace

Mesh MakeBox(const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = 0.5 * size;
  const Eigen::Vector3d ex(size.x(), 0, 0), ey(0, size.y(), 0), ez(0, 0, size.z());
  Mesh mesh;
  // Each face: corner, u edge, v edge with u x v pointing outward.
  AddQuad(mesh, Eigen::Vector3d(h.x(), -h.y(), -h.z()), ey, ez);    // +x
  AddQuad(mesh, Eigen::Vector3d(-h.x(), h.y(), -h.z()), -ey, ez);   // -x
  AddQuad(mesh, Eigen::Vector3d(h.x(), h.y(), -h.z()), -ex, ez);    // +y
  AddQuad(mesh, Eigen::Vector3d(-h.x(), -h.y(), -h.z()), ex, ez);   // -y
  AddQuad(mesh, Eigen::Vector3d(-h.x(), -h.y(), h.z()), ex, ey);    // +z
  AddQuad(mesh, Eigen::Vector3d(-h.x(), h.y(), -h.z()), ex, -ey);   // -z
  return mesh;
}

Mesh MakeUvSphere(double radius, int slices, int stacks) {
  Mesh mesh;
  for (int stack = 0; stack <= stacks; ++stack) {
    const double polar = M_PI * stack / stacks;  // 0 at the north pole
    for (int slice = 0; slice <= slices; ++slice) {
      const double azimuth = 2.0 * M_PI * slice / slices;
      const Eigen::Vector3d direction(std::sin(polar) * std::cos(azimuth),
                                      std::sin(polar) * std::sin(azimuth), std::cos(polar));
      mesh.vertices.push_back(radius * direction);
      mesh.normals.push_back(direction);
      mesh.uvs.emplace_back(static_cast<double>(slice) / slices,
                            1.0 - static_cast<double>(stack) / stacks);
    }
  }
  const int row = slices + 1;
  for (int stack = 0; stack < stacks; ++stack) {
    for (int slice = 0; slice < slices; ++slice) {
      const int a = stack * row + slice, b = a + 1, c = a + row, d = c + 1;
      if (stack != 0) mesh.triangles.emplace_back(a, c, b);
      if (stack != stacks - 1) mesh.triangles.emplace_back(b, c, d);
    }
  }
  return mesh;
}

Mesh MakeCylinder(double radius, double height, int slices) {
  Mesh mesh;
  const double h = 0.5 * height;
  for (int slice = 0; slice <= slices; ++slice) {
    const double azimuth = 2.0 * M_PI * slice / slices;
    const Eigen::Vector3d radial(std::cos(azimuth), std::sin(azimuth), 0.0);
    for (int end = 0; end < 2; ++end) {
      mesh.vertices.push_back(radius * radial + Eigen::Vector3d(0, 0, end == 0 ? -h : h));
      mesh.normals.push_back(radial);
      mesh.uvs.emplace_back(static_cast<double>(slice) / slices, end);
    }
  }
  for (int slice = 0; slice < slices; ++slice) {
    const int a = 2 * slice, b = a + 1, c = a + 2, d = a + 3;
    mesh.triangles.emplace_back(a, c, d);
    mesh.triangles.emplace_back(a, d, b);
  }
  for (int end = 0; end < 2; ++end) {
    const double z = end == 0 ? -h : h;
    const Eigen::Vector3d normal(0, 0, end == 0 ? -1.0 : 1.0);
    const int centre = static_cast<int>(mesh.vertices.size());
    mesh.vertices.emplace_back(0, 0, z);
    mesh.normals.push_back(normal);
    mesh.uvs.emplace_back(0.5, 0.5);
    for (int slice = 0; slice < slices; ++slice) {
      const double azimuth = 2.0 * M_PI * slice / slices;
      mesh.vertices.emplace_back(radius * std::cos(azimuth), radius * std::sin(azimuth), z);
      mesh.normals.push_back(normal);
      mesh.uvs.emplace_back(0.5 + 0.5 * std::cos(azimuth), 0.5 + 0.5 * std::sin(azimuth));
    }
    for (int slice = 0; slice < slices; ++slice) {
      const int a = centre + 1 + slice, b = centre + 1 + (slice + 1) % slices;
      if (end == 1) {
        mesh.triangles.emplace_back(centre, a, b);
      } else {
        mesh.triangles.emplace_back(centre, b, a);
      }
    }
  }
  return mesh;
}

Mesh MakePlane(double size_x, double size_y, int cells) {
  Mesh mesh;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      const double u = static_cast<double>(i) / cells, v = static_cast<double>(j) / cells;
      mesh.vertices.emplace_back((u - 0.5) * size_x, (v - 0.5) * size_y, 0.0);
      mesh.normals.emplace_back(0, 0, 1);
      mesh.uvs.emplace_back(u, v);
    }
  }
  const int row = cells + 1;
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const int a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  }
  return mesh;
}

}  // namespace rrbench
