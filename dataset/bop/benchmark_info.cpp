#include "dataset/bop/benchmark_info.h"

#include "dataset/core/atomic_file.h"
#include "dataset/core/decimal_id.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {
BenchmarkInfo ReadBenchmarkInfo(const std::filesystem::path& bench_dir) {
  const std::filesystem::path path = bench_dir / "benchmark.json";
  const nlohmann::json document = ReadJsonFile(path);
  const JsonReader root(document, path.string());
  BenchmarkInfo info;
  info.format_version = root["format_version"].Int();
  if (info.format_version != 1) root["format_version"].Fail("expected format version 1");
  info.preset = root["preset"].String();
  info.seed = root["seed"].UInt64();
  info.generator_version = root["generator_version"].String();
  const JsonReader families = root["families"];
  for (size_t i = 0; i < families.Size(); ++i) {
    const JsonReader entry = families[i];
    FamilyInfo family;
    family.name = entry["name"].String();
    if (family.name.empty() || family.name.find('/') != std::string::npos) {
      entry["name"].Fail("expected a folder name");
    }
    family.scene_ids = entry["scene_ids"].Ints();
    family.obj_ids = entry["obj_ids"].Ints();
    family.videos = entry["videos"].Int();
    family.episodes = entry["episodes"].Int();
    family.events = entry["events"].Int();
    if (entry.Has("sensor")) {
      entry["sensor"].ExpectObject();
      family.sensor = entry.value()["sensor"];
    }
    family.extra = UnknownMembers(entry.value(), {"name", "scene_ids", "obj_ids", "videos", "episodes", "events", "sensor"});
    info.families.push_back(family);
  }
  if (root.Has("objects")) {
    const JsonReader objects = root["objects"];
    objects.ExpectObject();
    for (const auto& item : objects.value().items()) {
      const JsonReader entry = objects[item.key()];
      const std::optional<int> obj_id = ParseDecimalId(item.key());
      if (!obj_id || *obj_id <= 0) entry.Fail("expected a positive integer obj_id as key");
      entry.RejectUnknownKeys({"name", "family"});
      info.objects[*obj_id] = ObjectInfo{entry["name"].String(), entry["family"].String()};
    }
  }
  info.extra = UnknownMembers(document, {"format_version", "preset", "seed", "generator_version", "families", "objects"});
  return info;
}

void WriteBenchmarkInfo(const BenchmarkInfo& info, const std::filesystem::path& bench_dir) {
  nlohmann::ordered_json document;
  document["format_version"] = info.format_version;
  document["preset"] = info.preset;
  document["seed"] = info.seed;
  document["generator_version"] = info.generator_version;
  document["families"] = nlohmann::ordered_json::array();
  for (const FamilyInfo& family : info.families) {
    nlohmann::ordered_json entry;
    entry["name"] = family.name;
    entry["scene_ids"] = family.scene_ids;
    entry["obj_ids"] = family.obj_ids;
    entry["videos"] = family.videos;
    entry["episodes"] = family.episodes;
    entry["events"] = family.events;
    entry["sensor"] = family.sensor;
    for (const auto& item : family.extra.items()) entry[item.key()] = item.value();
    document["families"].push_back(entry);
  }
  document["objects"] = nlohmann::ordered_json::object();
  for (const auto& [obj_id, object] : info.objects) {
    document["objects"][std::to_string(obj_id)] = {{"name", object.name}, {"family", object.family}};
  }
  for (const auto& item : info.extra.items()) document[item.key()] = item.value();
  WriteFileAtomically(bench_dir / "benchmark.json", document.dump(2) + "\n");
}

}  // namespace rrbench
