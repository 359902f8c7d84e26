// libFuzzer target: ReadGtInfoJson, the scene_gt_info.json reader of ReadBopScene, with arbitrary
// bytes as the file, against the scene_gt.json of tests/data/sample_scene (images 0-5, two
// instances each; read once). Bad input must end in an InputError.
#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "dataset/bop/bop_scene.h"
#include "dataset/core/input_error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path scene = [] {
    const std::filesystem::path dir = rrbench::fuzz::WorkDir("scene_gt_info") / "data" / "000001";
    std::filesystem::create_directories(dir);
    rrbench::fuzz::CopySourceFile("tests/data/sample_scene/scene_camera.json", dir / "scene_camera.json");
    rrbench::fuzz::CopySourceFile("tests/data/sample_scene/scene_gt.json", dir / "scene_gt.json");
    return dir;
  }();
  static const std::map<int, std::vector<rrbench::GtPose>> gt = rrbench::ReadBopScene(scene).gt;
  rrbench::fuzz::WriteBytes(scene / "scene_gt_info.json", data, size);
  try {
    rrbench::ReadGtInfoJson(scene / "scene_gt_info.json", gt);
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
