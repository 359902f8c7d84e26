// libFuzzer target: ReadResultsJsonl on arbitrary bytes. Bad input must end in an InputError.
#include <cstdint>
#include <filesystem>

#include "dataset/bop/results_io.h"
#include "dataset/core/input_error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path path = rrbench::fuzz::WorkDir("results_jsonl") / "results.jsonl";
  rrbench::fuzz::WriteBytes(path, data, size);
  try {
    rrbench::ReadResultsJsonl(path);
  } catch (const rrbench::InputError& error) {
    rrbench::fuzz::Rejected(error);
  }
  return 0;
}
