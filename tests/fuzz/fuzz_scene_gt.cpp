// libFuzzer target: ReadBopScene with arbitrary bytes as scene_gt.json (scene_camera.json of
// tests/data/sample_scene, images 0-5; no scene_gt_info.json). Bad input must end in an InputError.
#include <cstdint>
#include <filesystem>

#include "dataset/bop/bop_scene.h"
#include "dataset/core/input_error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path scene = [] {
    const std::filesystem::path dir = rrbench::fuzz::WorkDir("scene_gt") / "data" / "000001";
    std::filesystem::create_directories(dir);
    rrbench::fuzz::CopySourceFile("tests/data/sample_scene/scene_camera.json", dir / "scene_camera.json");
    return dir;
  }();
  rrbench::fuzz::WriteBytes(scene / "scene_gt.json", data, size);
  try {
    rrbench::ReadBopScene(scene);
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
