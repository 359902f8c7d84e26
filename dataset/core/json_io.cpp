#include "dataset/core/json_io.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"

namespace rrbench {

namespace {

// nlohmann parses without recursion but copies, compares and prints nested values recursively,
// so a document nested a million deep (a few MB of brackets) would overflow the stack after it
// parsed; no rrbench file nests more than a few levels.
constexpr int kMaxJsonDepth = 256;

// The deepest nesting of brackets outside strings in `text` (exact for valid JSON).
int JsonDepth(const std::string& text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

nlohmann::json ParseJson(const std::string& text, const std::string& file, const std::string& where) {
  if (JsonDepth(text) > kMaxJsonDepth) {
    throw InputError(file, where, "expected JSON nested at most " + std::to_string(kMaxJsonDepth) + " levels deep");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    throw InputError(file, where, "expected valid JSON (parse error at byte " + std::to_string(error.byte) + ")");
  } catch (const nlohmann::json::exception& error) {  // e.g. out_of_range: a number like 1e999
    throw InputError(file, where, std::string("expected valid JSON (") + error.what() + ")");
  }
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  return ParseJson(ReadFileToString(path), path.string());
}

void WriteJsonFile(const nlohmann::json& value, const std::filesystem::path& path, int indent) {
  WriteFileAtomically(path, value.dump(indent) + "\n");
}

nlohmann::json UnknownMembers(const nlohmann::json& object, const std::vector<std::string>& known) {
  nlohmann::json extra = nlohmann::json::object();
  for (const auto& item : object.items()) {
    if (std::find(known.begin(), known.end(), item.key()) == known.end()) extra[item.key()] = item.value();
  }
  return extra;
}

bool JsonReader::Has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

JsonReader JsonReader::operator[](const std::string& key) const {
  ExpectObject();
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  const auto it = value_->find(key);
  if (it == value_->end()) {
    throw InputError(file_, child_path, "expected this key (missing)");
  }
  return JsonReader(*it, file_, child_path);
}

JsonReader JsonReader::operator[](size_t index) const {
  ExpectArray();
  if (index >= value_->size()) Fail("expected at least " + std::to_string(index + 1) + " elements");
  return JsonReader((*value_)[index], file_, path_ + "[" + std::to_string(index) + "]");
}

size_t JsonReader::Size() const {
  ExpectArray();
  return value_->size();
}

void JsonReader::Fail(const std::string& expected) const {
  throw InputError(file_, path_, expected);
}

void JsonReader::ExpectObject() const {
  if (!value_->is_object()) Fail("expected an object");
}

void JsonReader::ExpectArray() const {
  if (!value_->is_array()) Fail("expected an array");
}

double JsonReader::Number() const {
  if (!value_->is_number()) Fail("expected a number");
  const double number = value_->get<double>();
  if (!std::isfinite(number)) Fail("expected a finite number");
  return number;
}

int JsonReader::Int() const {
  if (!value_->is_number_integer()) Fail("expected an integer");
  const int64_t number = value_->get<int64_t>();
  if (number < std::numeric_limits<int>::min() || number > std::numeric_limits<int>::max()) {
    Fail("expected an integer in the int range");
  }
  return static_cast<int>(number);
}

uint64_t JsonReader::UInt64() const {
  if (!value_->is_number_unsigned() && !(value_->is_number_integer() && value_->get<int64_t>() >= 0)) {
    Fail("expected a non-negative integer");
  }
  return value_->get<uint64_t>();
}

bool JsonReader::Bool() const {
  if (!value_->is_boolean()) Fail("expected true or false");
  return value_->get<bool>();
}

std::string JsonReader::String() const {
  if (!value_->is_string()) Fail("expected a string");
  return value_->get<std::string>();
}

std::vector<double> JsonReader::Numbers(int count) const {
  const std::string expectation =
      count >= 0 ? "expected an array of " + std::to_string(count) + " numbers"
                 : "expected an array of numbers";
  if (!value_->is_array() || (count >= 0 && static_cast<int>(value_->size()) != count)) {
    Fail(expectation);
  }
  std::vector<double> numbers;
  numbers.reserve(value_->size());
  for (const nlohmann::json& element : *value_) {
    if (!element.is_number()) Fail(expectation);
    const double number = element.get<double>();
    if (!std::isfinite(number)) Fail(expectation + " (finite)");
    numbers.push_back(number);
  }
  return numbers;
}

std::vector<int> JsonReader::Ints() const {
  ExpectArray();
  std::vector<int> numbers;
  for (size_t i = 0; i < value_->size(); ++i) numbers.push_back((*this)[i].Int());
  return numbers;
}

void JsonReader::RejectKeysNotIn(const nlohmann::json& defaults) const {
  std::vector<std::string> allowed;
  for (const auto& item : defaults.items()) allowed.push_back(item.key());
  RejectUnknownKeys(allowed);
}

void JsonReader::Read(const std::string& key, double& value) const {
  if (Has(key)) value = (*this)[key].Number();
}
void JsonReader::Read(const std::string& key, int& value) const {
  if (Has(key)) value = (*this)[key].Int();
}
void JsonReader::Read(const std::string& key, uint64_t& value) const {
  if (Has(key)) value = (*this)[key].UInt64();
}
void JsonReader::Read(const std::string& key, bool& value) const {
  if (Has(key)) value = (*this)[key].Bool();
}
void JsonReader::Read(const std::string& key, std::vector<double>& value) const {
  if (Has(key)) value = (*this)[key].Numbers();
}
void JsonReader::Read(const std::string& key, std::vector<int>& value) const {
  if (Has(key)) value = (*this)[key].Ints();
}

void JsonReader::RejectUnknownKeys(const std::vector<std::string>& allowed) const {
  ExpectObject();
  for (const auto& item : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      std::string known;
      for (const std::string& key : allowed) known += (known.empty() ? "" : ", ") + key;
      throw InputError(file_, path_.empty() ? item.key() : path_ + "." + item.key(),
                       "unknown key (expected one of: " + known + ")");
    }
  }
}

}  // namespace rrbench
