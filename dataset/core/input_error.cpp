#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

std::string Compose(const std::string& file, const std::string& field,
                    const std::string& expected) {
  std::string message;
  if (!file.empty()) message += file + ": ";
  if (!field.empty()) message += field + ": ";
  message += expected;
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return message;
}

}  // namespace

InputError::InputError(const std::string& file, const std::string& field,
                       const std::string& expected)
    : std::runtime_error(Compose(file, field, expected)), file_(file), field_(field) {}

}  // namespace rrbench
