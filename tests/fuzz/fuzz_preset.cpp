// libFuzzer target: ReadPreset with arbitrary bytes as a preset. Its folder holds the scenario
// scripts a preset may name: scenes/<family>/ (as "franka/pick_place.json", ...) and the test
// scripts of tests/data/scenes/ (as "tiny_franka.json", ...). Bad input must end in an InputError.
#include <cstdint>
#include <filesystem>

#include "dataset/core/input_error.h"
#include "dataset/scenarios/scenario_script.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path dir = rrbench::fuzz::WorkDir("preset");
    const std::filesystem::path source(RRBENCH_SOURCE_DIR);
    for (const char* family : {"franka", "drone", "dingo"}) {
      std::filesystem::create_directory_symlink(source / "scenes" / family, dir / family);
    }
    for (const char* script : {"tiny_franka.json", "tiny_drone.json", "tiny_dingo.json"}) {
      rrbench::fuzz::CopySourceFile(std::string("tests/data/scenes/") + script, dir / script);
    }
    return dir;
  }();
  rrbench::fuzz::WriteBytes(folder / "preset.json", data, size);
  try {
    rrbench::ReadPreset(folder / "preset.json");
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
