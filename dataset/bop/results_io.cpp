#include "dataset/bop/results_io.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "dataset/core/atomic_file.h"
#include "dataset/core/file_rotation.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream stream(text);
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::vector<double> ParseNumbers(const std::string& text, size_t count, const std::string& file,
                                 const std::string& field) {
  std::vector<double> numbers;
  std::istringstream stream(text);
  std::string token;
  while (stream >> token) {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) {
      throw InputError(file, field, "expected a number (got \"" + token + "\")");
    }
    if (!std::isfinite(value)) throw InputError(file, field, "expected finite numbers (got \"" + token + "\")");
    numbers.push_back(value);
  }
  if (numbers.size() != count) {
    throw InputError(file, field, "expected " + std::to_string(count) + " numbers (got " +
                                      std::to_string(numbers.size()) + ")");
  }
  return numbers;
}

int ParseInt(const std::string& text, const std::string& file, const std::string& field) {
  const std::vector<double> value = ParseNumbers(text, 1, file, field);
  if (value[0] != std::floor(value[0]) || std::abs(value[0]) > 2e9) {
    throw InputError(file, field, "expected an integer (got \"" + text + "\")");
  }
  return static_cast<int>(value[0]);
}

FileRotation RotationFrom(const std::vector<double>& values, const std::string& file, const std::string& field) {
  Eigen::Matrix3d rotation;
  for (int i = 0; i < 9; ++i) rotation(i / 3, i % 3) = values[i];
  return CheckFileRotation(rotation, file, field);
}

/// Calls `body(line, where)` for every non-empty line of `text`, without its line break (LF or
/// CRLF); `where` is "line N", N counted from 1 over all lines, for error messages.
void ForEachNumberedLine(const std::string& text,
                         const std::function<void(const std::string& line, int line_number,
                                                  const std::string& where)>& body) {
  std::istringstream stream(text);
  std::string line;
  int line_number = 0;
  while (std::getline(stream, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    body(line, line_number, "line " + std::to_string(line_number));
  }
}

std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace

std::vector<FrameResult> ReadBopResultsCsv(const fs::path& path) {
  const std::string text = ReadFileToString(path);
  const std::string file = path.string();
  std::vector<FrameResult> results;
  ForEachNumberedLine(text, [&](const std::string& line, int line_number, const std::string& where) {
    if (line_number == 1 && line.rfind("scene_id", 0) == 0) return;
    const std::vector<std::string> columns = Split(line, ',');
    if (columns.size() != 7) {
      throw InputError(file, where, "expected 7 columns scene_id,im_id,obj_id,score,R,t,time (got " +
                                        std::to_string(columns.size()) + ")");
    }
    FrameResult result;
    result.scene_id = ParseInt(columns[0], file, where + ": scene_id");
    result.im_id = ParseInt(columns[1], file, where + ": im_id");
    result.obj_id = ParseInt(columns[2], file, where + ": obj_id");
    result.score = ParseNumbers(columns[3], 1, file, where + ": score")[0];
    const FileRotation rotation = RotationFrom(ParseNumbers(columns[4], 9, file, where + ": R"), file, where + ": R");
    result.rotation_projected = rotation.projected;
    const std::vector<double> t = ParseNumbers(columns[5], 3, file, where + ": t");
    result.file_translation_mm = Eigen::Vector3d(t[0], t[1], t[2]);
    result.cam_from_obj = Rigid3d(rotation.rotation, *result.file_translation_mm / 1000.0);
    result.time_s = ParseNumbers(columns[6], 1, file, where + ": time")[0];
    results.push_back(result);
  });
  return results;
}

void WriteBopResultsCsv(const std::vector<FrameResult>& results, const fs::path& path) {
  std::string text = "scene_id,im_id,obj_id,score,R,t,time\n";
  for (const FrameResult& result : results) {
    if (!result.cam_from_obj) continue;
    text += std::to_string(result.scene_id) + "," + std::to_string(result.im_id) + "," +
            std::to_string(result.obj_id) + "," + FormatNumber(result.score) + ",";
    for (int i = 0; i < 9; ++i) {
      text += (i ? " " : "") + FormatNumber(result.cam_from_obj->rotation(i / 3, i % 3));
    }
    text += ",";
    for (int i = 0; i < 3; ++i) text += (i ? " " : "") + FormatNumber(result.cam_from_obj->translation[i] * 1000.0);
    text += "," + FormatNumber(result.time_s) + "\n";
  }
  WriteFileAtomically(path, text);
}

std::vector<FrameResult> ReadResultsJsonl(const fs::path& path) {
  const std::string text = ReadFileToString(path);
  const std::string file = path.string();
  std::vector<FrameResult> results;
  ForEachNumberedLine(text, [&](const std::string& line, int, const std::string& where) {
    // ParseJson: the nesting limit of every JSON file (a line nested a million deep would
    // overflow the stack when `signals` is copied) and a number like 7e777 (found by fuzzing).
    const nlohmann::json document = ParseJson(line, file, where);
    const JsonReader entry(document, file, where);
    entry.RejectUnknownKeys({"scene_id", "im_id", "obj_id", "episode_id", "score", "cam_R_m2c", "cam_t_m2c",
                             "time_s", "state", "module_ms", "signals"});
    FrameResult result;
    result.scene_id = entry["scene_id"].Int();
    result.im_id = entry["im_id"].Int();
    result.obj_id = entry["obj_id"].Int();
    if (entry.Has("episode_id")) result.episode_id = entry["episode_id"].Int();
    result.score = entry["score"].Number();
    const bool has_rotation = entry.Has("cam_R_m2c") && !document["cam_R_m2c"].is_null();
    const bool has_translation = entry.Has("cam_t_m2c") && !document["cam_t_m2c"].is_null();
    if (has_rotation != has_translation) entry.Fail("expected both cam_R_m2c and cam_t_m2c, or neither");
    if (has_rotation) {
      const FileRotation rotation = RotationFrom(entry["cam_R_m2c"].Numbers(9), file, entry["cam_R_m2c"].path());
      result.rotation_projected = rotation.projected;
      const std::vector<double> t = entry["cam_t_m2c"].Numbers(3);
      result.file_translation_mm = Eigen::Vector3d(t[0], t[1], t[2]);
      result.cam_from_obj = Rigid3d(rotation.rotation, *result.file_translation_mm / 1000.0);
    }
    if (entry.Has("time_s")) result.time_s = entry["time_s"].Number();
    if (entry.Has("state")) result.state = entry["state"].String();
    if (entry.Has("module_ms")) {
      const JsonReader modules = entry["module_ms"];
      modules.ExpectObject();
      for (const auto& item : document["module_ms"].items()) result.module_ms[item.key()] = modules[item.key()].Number();
    }
    if (entry.Has("signals")) {
      entry["signals"].ExpectObject();
      result.signals = document["signals"];
    }
    results.push_back(result);
  });
  return results;
}

void WriteResultsJsonl(const std::vector<FrameResult>& results, const fs::path& path) {
  std::string text;
  for (const FrameResult& result : results) {
    nlohmann::ordered_json entry;
    entry["scene_id"] = result.scene_id;
    entry["im_id"] = result.im_id;
    entry["obj_id"] = result.obj_id;
    if (result.episode_id >= 0) entry["episode_id"] = result.episode_id;
    entry["score"] = result.score;
    if (result.cam_from_obj) {
      nlohmann::ordered_json rotation = nlohmann::ordered_json::array();
      for (int i = 0; i < 9; ++i) rotation.push_back(result.cam_from_obj->rotation(i / 3, i % 3));
      entry["cam_R_m2c"] = rotation;
      const Eigen::Vector3d t_mm = result.cam_from_obj->translation * 1000.0;
      entry["cam_t_m2c"] = {t_mm.x(), t_mm.y(), t_mm.z()};
    } else {
      entry["cam_R_m2c"] = nullptr;
      entry["cam_t_m2c"] = nullptr;
    }
    entry["time_s"] = result.time_s;
    if (!result.state.empty()) entry["state"] = result.state;
    if (!result.module_ms.empty()) entry["module_ms"] = result.module_ms;
    if (!result.signals.empty()) entry["signals"] = result.signals;
    text += entry.dump() + "\n";
  }
  WriteFileAtomically(path, text);
}

}  // namespace rrbench
