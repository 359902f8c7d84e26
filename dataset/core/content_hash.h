#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace rrbench {

/// 64-bit FNV-1a of `bytes` (offset basis 0xcbf29ce484222325, prime 0x100000001b3), written as
/// 16 lower-case hex digits: the content hash benchmark.json records for every asset file.
std::string Fnv1a64Hex(const std::string& bytes);

/// Fnv1a64Hex of the whole file at `path`. Throws InputError naming the file when it cannot be
/// read.
std::string FileContentHash(const std::filesystem::path& path);

}  // namespace rrbench
