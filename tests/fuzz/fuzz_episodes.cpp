// libFuzzer target: ReadSceneEpisodes with arbitrary bytes as a scene's episodes.json. Bad input
// must end in an InputError.
#include <cstdint>
#include <filesystem>

#include "dataset/bop/episodes.h"
#include "dataset/core/input_error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path scene = rrbench::fuzz::WorkDir("episodes");
  rrbench::fuzz::WriteBytes(scene / "episodes.json", data, size);
  try {
    rrbench::ReadSceneEpisodes(scene);
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
