// libFuzzer target: LoadMesh (assimp) with arbitrary bytes as an OBJ file, in millimetres with +y
// up (the path that scales and rotates). Its folder holds "box.mtl" and a 2x2 "texture.png" that
// the OBJ may name. Bad input must end in an InputError; a mesh that loads has triangles, finite
// vertices, normals, colours and UVs, indices in range and one entry per vertex in each attribute
// it has (normals always).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "dataset/core/input_error.h"
#include "dataset/core/mesh_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path path = [] {
    const std::filesystem::path dir = rrbench::fuzz::WorkDir("mesh");
    cv::imwrite((dir / "texture.png").string(), cv::Mat(2, 2, CV_8UC3, cv::Scalar(10, 200, 30)));
    const std::string mtl = "newmtl skin\nKd 0.8 0.2 0.1\nmap_Kd texture.png\n";
    rrbench::fuzz::WriteBytes(dir / "box.mtl", reinterpret_cast<const uint8_t*>(mtl.data()), mtl.size());
    return dir / "model.obj";
  }();
  rrbench::fuzz::WriteBytes(path, data, size);
  rrbench::MeshLoadOptions options;
  options.scale_to_metres = 0.001;
  options.up_axis = "y";
  rrbench::Mesh mesh;
  try {
    mesh = rrbench::LoadMesh(path, options);
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
    return 0;
  }
  const size_t count = mesh.vertices.size();
  rrbench::fuzz::Require(!mesh.triangles.empty(), "at least one triangle");
  for (const Eigen::Vector3d& vertex : mesh.vertices) rrbench::fuzz::Require(vertex.allFinite(), "finite vertices");
  for (const Eigen::Vector3d& normal : mesh.normals) rrbench::fuzz::Require(normal.allFinite(), "finite normals");
  for (const Eigen::Vector3d& color : mesh.colors) rrbench::fuzz::Require(color.allFinite(), "finite colours");
  for (const Eigen::Vector2d& uv : mesh.uvs) rrbench::fuzz::Require(uv.allFinite(), "finite UVs");
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      rrbench::fuzz::Require(triangle[k] >= 0 && static_cast<size_t>(triangle[k]) < count, "indices in range");
    }
  }
  rrbench::fuzz::Require(mesh.normals.size() == count, "one normal per vertex");
  rrbench::fuzz::Require(mesh.colors.empty() || mesh.colors.size() == count, "one colour per vertex");
  rrbench::fuzz::Require(mesh.uvs.empty() || mesh.uvs.size() == count, "one UV per vertex");
  rrbench::fuzz::Require(mesh.texture.empty() || mesh.texture.type() == CV_8UC3, "an 8-bit BGR texture");
  return 0;
}
