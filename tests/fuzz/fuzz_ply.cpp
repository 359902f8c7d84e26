// libFuzzer target: ReadPly with arbitrary bytes as a PLY file (its folder holds a 2x2 texture,
// "texture.png", that a "comment TextureFile" line may name). Bad input must end in an
// InputError; a mesh that is read has its indices in range and one entry per vertex in each
// attribute it has.
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/ply_reader.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path path = [] {
    const std::filesystem::path dir = rrbench::fuzz::WorkDir("ply");
    cv::imwrite((dir / "texture.png").string(), cv::Mat(2, 2, CV_8UC3, cv::Scalar(10, 200, 30)));
    return dir / "model.ply";
  }();
  rrbench::fuzz::WriteBytes(path, data, size);
  rrbench::Mesh mesh;
  try {
    mesh = rrbench::ReadPly(path);
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
    return 0;
  }
  const size_t count = mesh.vertices.size();
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      rrbench::fuzz::Require(triangle[k] >= 0 && static_cast<size_t>(triangle[k]) < count, "indices in range");
    }
  }
  rrbench::fuzz::Require(mesh.normals.empty() || mesh.normals.size() == count, "one normal per vertex");
  rrbench::fuzz::Require(mesh.colors.empty() || mesh.colors.size() == count, "one colour per vertex");
  rrbench::fuzz::Require(mesh.uvs.empty() || mesh.uvs.size() == count, "one UV per vertex");
  rrbench::fuzz::Require(mesh.texture.empty() || mesh.texture.type() == CV_8UC3, "an 8-bit BGR texture");
  return 0;
}
