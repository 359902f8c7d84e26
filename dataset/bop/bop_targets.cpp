#include "dataset/bop/bop_targets.h"

#include "dataset/core/json_io.h"

namespace rrbench {

BopTargets ReadBopTargets(const std::filesystem::path& path) {
  const nlohmann::json document = ReadJsonFile(path);
  const JsonReader root(document, path.string());
  BopTargets targets;
  for (size_t i = 0; i < root.Size(); ++i) {
    const JsonReader entry = root[i];
    entry.RejectUnknownKeys({"scene_id", "im_id", "obj_id", "inst_count"});
    const int scene_id = entry["scene_id"].Int(), im_id = entry["im_id"].Int(), obj_id = entry["obj_id"].Int();
    if (entry["inst_count"].Int() < 1) entry["inst_count"].Fail("expected an instance count >= 1");
    if (!targets.targets.insert({scene_id, im_id, obj_id}).second) {
      entry.Fail("expected each (scene_id, im_id, obj_id) once");
    }
  }
  return targets;
}

std::filesystem::path FindBopTargetsFile(const std::filesystem::path& dataset_dir) {
  const std::filesystem::path path = dataset_dir / "test_targets_bop19.json";
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) ? path : std::filesystem::path();
}

}  // namespace rrbench
