#pragma once

#include <stdexcept>
#include <string>

namespace rrbench {

/// Bad input from outside the program: a file, a field of it, a command-line value.
///
/// The message is one line, `FILE: FIELD: expected EXPECTATION`, so that a command-line program
/// can print it as it is and exit with code 2. Use `file` = "" when no file is involved and
/// `field` = "" when the whole file is at fault.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& expected);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

}  // namespace rrbench
