#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rrbench {

/// One scenario family of a benchmark (a folder `<bench>/<name>/` of scene folders).
struct FamilyInfo {
  std::string name;             ///< folder name: "franka", "drone", "dingo", ...
  std::vector<int> scene_ids;   ///< scene folders of the family
  std::vector<int> obj_ids;     ///< objects tracked in the family
  int videos = 0;
  int episodes = 0;
  int events = 0;
  nlohmann::json sensor = nlohmann::json::object();  ///< sensor model and its parameters
  nlohmann::json extra = nlohmann::json::object();   ///< other keys, kept for writing back
};

/// One object of a benchmark's models/ folder.
struct ObjectInfo {
  std::string name;    ///< e.g. "cracker_box", "quad1", "dingo_teal"
  std::string family;  ///< family it belongs to
};

/// The rrbench extension file benchmark.json (docs/episode_format.md). Scene ids are unique
/// across the whole benchmark, so one results file covers every family.
struct BenchmarkInfo {
  int format_version = 1;
  std::string preset;
  uint64_t seed = 0;
  std::string generator_version;
  std::vector<FamilyInfo> families;
  std::map<int, ObjectInfo> objects;  ///< by obj_id
  nlohmann::json extra = nlohmann::json::object();
};

/// Reads `bench_dir`/benchmark.json; throws InputError naming the file and key path.
BenchmarkInfo ReadBenchmarkInfo(const std::filesystem::path& bench_dir);
/// Writes `bench_dir`/benchmark.json atomically.
void WriteBenchmarkInfo(const BenchmarkInfo& info, const std::filesystem::path& bench_dir);

}  // namespace rrbench
