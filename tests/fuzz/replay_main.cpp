// The corpus replay of a fuzz target in the ordinary build (RRBENCH_FUZZ=OFF): feeds every file
// of the folder given (its corpus, crash inputs included) to the target's LLVMFuzzerTestOneInput,
// in name order. A crash or an exception escaping the target fails the run (an InputError is
// caught inside the target), so every input kept in a corpus stays a regression test.
//   rrbench_fuzz_replay_<target> tests/fuzz/corpus/<target>
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " CORPUS_FOLDER\n";
    return 2;
  }
  std::error_code error;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1], error)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  if (error || files.empty()) {
    std::cerr << argv[1] << ": expected a folder with at least one input\n";
    return 2;
  }
  std::sort(files.begin(), files.end());
  ::setenv("RRBENCH_FUZZ_VERBOSE", "1", 1);  // each input's InputError, if any, in the log
  for (const std::filesystem::path& file : files) {
    std::ifstream stream(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
    std::cerr << file.filename().string() << " (" << bytes.size() << " bytes)" << std::endl;
    try {
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& exception) {
      std::cerr << file.string() << ": an exception escaped the parser: " << exception.what() << "\n";
      return 1;
    } catch (...) {
      std::cerr << file.string() << ": an exception of unknown type escaped the parser\n";
      return 1;
    }
  }
  std::cerr << files.size() << " inputs replayed\n";
  return 0;
}
