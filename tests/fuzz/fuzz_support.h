// Shared by the libFuzzer targets and their corpus replay: a private folder per process and the
// fuzz input written into it as a file, for parsers that read files.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace rrbench::fuzz {

/// A folder of this process under the temp folder, made on first use and removed at exit.
inline const std::filesystem::path& WorkDir(const std::string& target) {
  static const std::filesystem::path dir = [&] {
    const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                       ("rrbench_fuzz_" + target + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    return path;
  }();
  static const bool registered = [] {
    std::atexit([] {
      std::error_code error;
      std::filesystem::remove_all(dir, error);
    });
    return true;
  }();
  (void)registered;
  return dir;
}

/// Writes `size` bytes at `data` to `path` (replacing it).
inline void WriteBytes(const std::filesystem::path& path, const uint8_t* data, size_t size) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

/// Copies a file of the source tree (RRBENCH_SOURCE_DIR/`relative`) to `path`.
inline void CopySourceFile(const std::string& relative, const std::filesystem::path& path) {
  std::filesystem::copy_file(std::filesystem::path(RRBENCH_SOURCE_DIR) / relative, path,
                             std::filesystem::copy_options::overwrite_existing);
}

/// Called with the InputError a target caught: prints it when RRBENCH_FUZZ_VERBOSE is set (the
/// corpus replay sets it, so its log says which inputs were accepted and why others were not).
inline void Rejected(const std::exception& error) {
  if (std::getenv("RRBENCH_FUZZ_VERBOSE") != nullptr) std::fprintf(stderr, "  rejected: %s\n", error.what());
}

/// A property the parser promises for what it accepts: when it does not hold, says which and
/// aborts (a finding, like a crash).
inline void Require(bool holds, const char* property) {
  if (holds) return;
  std::fprintf(stderr, "fuzz property violated: %s\n", property);
  std::abort();
}

}  // namespace rrbench::fuzz
