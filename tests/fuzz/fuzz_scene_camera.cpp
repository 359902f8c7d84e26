// libFuzzer target: ReadBopScene with arbitrary bytes as scene_camera.json (scene_gt.json is
// "{}", no scene_gt_info.json, no images). Bad input must end in an InputError.
#include <cstdint>
#include <filesystem>

#include "dataset/bop/bop_scene.h"
#include "dataset/core/input_error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // data/<scene>/: the scene reader looks two folders up for a dataset's camera*.json (none here).
  static const std::filesystem::path scene = [] {
    const std::filesystem::path dir = rrbench::fuzz::WorkDir("scene_camera") / "data" / "000001";
    std::filesystem::create_directories(dir);
    const uint8_t empty[] = {'{', '}'};
    rrbench::fuzz::WriteBytes(dir / "scene_gt.json", empty, sizeof(empty));
    return dir;
  }();
  rrbench::fuzz::WriteBytes(scene / "scene_camera.json", data, size);
  try {
    rrbench::ReadBopScene(scene);
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
