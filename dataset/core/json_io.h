#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rrbench {

/// Parses a JSON file; throws InputError naming the file when it is missing, unreadable or
/// malformed (with the parser's byte position).
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

/// Parses `text` (a file's contents, or one line of a JSONL file) as ReadJsonFile does: a
/// document nested deeper than 256 levels is refused before it is parsed (nlohmann copies and
/// prints nested values recursively), malformed JSON or a number out of range is an InputError
/// naming `file` and `where` (e.g. "line 3").
nlohmann::json ParseJson(const std::string& text, const std::string& file, const std::string& where = "");

/// Writes `value` atomically, pretty-printed with `indent` spaces (or compact when negative),
/// followed by a newline. Doubles are written with round-trip precision.
void WriteJsonFile(const nlohmann::json& value, const std::filesystem::path& path, int indent = 2);

/// The members of `object` whose keys are not in `known` (kept by readers so that writers can
/// write back what they did not understand).
nlohmann::json UnknownMembers(const nlohmann::json& object, const std::vector<std::string>& known);

/// Typed access to a JSON document with errors that name the file and the key path, for
/// example `scene_gt.json: "12"[0].cam_t_m2c: expected an array of 3 numbers`.
class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string file, std::string path = "")
      : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  bool Has(const std::string& key) const;
  /// The member `key` of an object (throws when this is not an object or the key is missing).
  JsonReader operator[](const std::string& key) const;
  /// Element `index` of an array.
  JsonReader operator[](size_t index) const;
  size_t Size() const;  ///< elements of an array (throws when not an array)

  double Number() const;      ///< a finite number
  int Int() const;            ///< an integer that fits an int
  uint64_t UInt64() const;    ///< a non-negative integer
  bool Bool() const;
  std::string String() const;
  /// An array of exactly `count` finite numbers (any count when count < 0).
  std::vector<double> Numbers(int count = -1) const;
  std::vector<int> Ints() const;

  /// Throws for any member of this object not in `allowed`.
  void RejectUnknownKeys(const std::vector<std::string>& allowed) const;
  /// Throws for any member of this object that `defaults` (an options struct's ToJson()) lacks.
  void RejectKeysNotIn(const nlohmann::json& defaults) const;

  /// Reads member `key` into `value` when it is present and keeps `value` otherwise: the
  /// options-struct idiom "the keys given, over the defaults".
  void Read(const std::string& key, double& value) const;
  void Read(const std::string& key, int& value) const;
  void Read(const std::string& key, uint64_t& value) const;
  void Read(const std::string& key, bool& value) const;
  void Read(const std::string& key, std::vector<double>& value) const;
  void Read(const std::string& key, std::vector<int>& value) const;
  /// An options struct read, when the member `key` is present, by `T::FromJson(member,
  /// file() + ": " + key)` (whose errors then name the file and the key).
  template <typename T>
  void ReadOptions(const std::string& key, T& value) const {
    if (Has(key)) value = T::FromJson(value_->at(key), file_ + ": " + key);
  }
  /// Throws with this location and the expectation.
  [[noreturn]] void Fail(const std::string& expected) const;

  void ExpectObject() const;
  void ExpectArray() const;

 private:
  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace rrbench
