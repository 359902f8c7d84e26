#include "dataset/core/content_hash.h"

#include <cstdio>
#include <fstream>
#include <iterator>

#include "dataset/core/input_error.h"

namespace rrbench {

std::string Fnv1a64Hex(const std::string& bytes) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char byte : bytes) hash = (hash ^ static_cast<uint8_t>(byte)) * 0x100000001b3ULL;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string FileContentHash(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(path.string(), "", "expected a readable file");
  const std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  if (stream.bad()) throw InputError(path.string(), "", "expected a readable file");
  return Fnv1a64Hex(bytes);
}

}  // namespace rrbench
