// libFuzzer target: ReadScenarioScript with arbitrary bytes as a scenario script (its folder
// holds one mesh file, "box.obj", that an "assets" entry may name). Bad input must end in an
// InputError.
#include <cstdint>
#include <filesystem>
#include <string>

#include "dataset/core/input_error.h"
#include "dataset/scenarios/scenario_script.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path dir = rrbench::fuzz::WorkDir("scenario_script");
    const std::string box = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    rrbench::fuzz::WriteBytes(dir / "box.obj", reinterpret_cast<const uint8_t*>(box.data()), box.size());
    return dir;
  }();
  rrbench::fuzz::WriteBytes(folder / "script.json", data, size);
  try {
    rrbench::ReadScenarioScript(folder / "script.json");
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
