// libFuzzer target: ReadBenchmarkInfo with arbitrary bytes as benchmark.json, then what
// `rrbench run` prints of it (the stored motion profiles as Markdown; without stored profiles
// they are computed from scene folders, which are missing here). Bad input must end in an
// InputError.
#include <cstdint>
#include <filesystem>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/motion_profile.h"
#include "dataset/core/input_error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path bench = rrbench::fuzz::WorkDir("benchmark");
  rrbench::fuzz::WriteBytes(bench / "benchmark.json", data, size);
  try {
    const rrbench::BenchmarkInfo info = rrbench::ReadBenchmarkInfo(bench);
    rrbench::MotionProfilesToMarkdown(rrbench::BenchmarkMotionProfiles(bench, info));
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
