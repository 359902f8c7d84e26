#include "dataset/core/decimal_id.h"

namespace rrbench {

std::optional<int> ParseDecimalId(std::string_view text) {
  if (text.empty() || text.size() > 9) return std::nullopt;
  int id = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    id = id * 10 + (c - '0');
  }
  return id;
}

}  // namespace rrbench
