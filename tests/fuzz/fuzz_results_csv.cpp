// libFuzzer target: ReadBopResultsCsv on arbitrary bytes. Bad input must end in an InputError.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "dataset/bop/results_io.h"
#include "dataset/core/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("rrbench_fuzz_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream stream(path, std::ios::binary | std::ios::trunc);
    stream.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    rrbench::ReadBopResultsCsv(path);
  } catch (const rrbench::InputError&) {
  }
  return 0;
}
