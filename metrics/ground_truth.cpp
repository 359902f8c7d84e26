#include "metrics/ground_truth.h"

#include "dataset/bop/bop_scene.h"
#include "dataset/bop/bop_targets.h"
#include "dataset/core/decimal_id.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

fs::path SceneDir(const fs::path& bench_dir, const std::string& family, int scene_id) {
  return bench_dir / family / BopIdName(scene_id);
}

GroundTruth LoadGroundTruth(const fs::path& bench_dir, const GroundTruthSources& sources) {
  const fs::path annotation_dir = sources.annotation_dir.empty() ? bench_dir : sources.annotation_dir;
  const BenchmarkInfo benchmark = ReadBenchmarkInfo(annotation_dir);
  const std::optional<BopTargets> targets =
      sources.targets_file.empty() ? std::nullopt : std::optional<BopTargets>(ReadBopTargets(sources.targets_file));
  GroundTruth truth;
  truth.objects = benchmark.objects;
  for (const FamilyInfo& family : benchmark.families) {
    truth.families.push_back(family.name);
    for (int scene_id : family.scene_ids) {
      const fs::path scene_dir = SceneDir(bench_dir, family.name, scene_id);
      const fs::path annotation_scene_dir = SceneDir(annotation_dir, family.name, scene_id);
      BopScene scene = ReadBopScene(scene_dir);
      truth.rotations_projected += scene.rotations_projected;
      if (annotation_scene_dir != scene_dir) {
        std::error_code error;
        const fs::path info_path = annotation_scene_dir / "scene_gt_info.json";
        scene.gt_info = fs::exists(info_path, error) ? ReadGtInfoJson(info_path, scene.gt)
                                                     : std::map<int, std::vector<GtInfo>>{};
      }
      if (scene.gt_info.empty()) {
        throw InputError((annotation_scene_dir / "scene_gt_info.json").string(), "",
                         "a scene_gt_info.json with visib_fract (it decides the evaluated frames)");
      }
      const SceneEpisodes episodes = ReadSceneEpisodes(annotation_scene_dir);
      const std::string episodes_file = (annotation_scene_dir / "episodes.json").string();
      for (const EpisodeInfo& info : episodes.episodes) {
        const std::string field = "episodes[episode_id " + std::to_string(info.episode_id) + "]";
        if (!truth.objects.count(info.obj_id)) {
          throw InputError(episodes_file, field + ".obj_id",
                           "an object listed in benchmark.json (got " + std::to_string(info.obj_id) + ")");
        }
        GtEpisode episode;
        episode.scene_id = scene_id;
        episode.family = family.name;
        episode.info = info;
        for (int im_id = info.first_image; im_id <= info.last_image; ++im_id) {
          const auto gt = scene.gt.find(im_id);
          if (gt == scene.gt.end()) continue;
          if (targets && !targets->Contains(scene_id, im_id, info.obj_id)) {
            ++truth.images_outside_targets;
            continue;
          }
          if (info.gt_index >= static_cast<int>(gt->second.size()) ||
              gt->second[info.gt_index].obj_id != info.obj_id) {
            throw InputError(episodes_file, field,
                             "obj_id " + std::to_string(info.obj_id) + " at gt index " +
                                 std::to_string(info.gt_index) + " of image " + std::to_string(im_id) +
                                 " in scene_gt.json");
          }
          const auto gt_info = scene.gt_info.find(im_id);
          if (gt_info == scene.gt_info.end() || info.gt_index >= static_cast<int>(gt_info->second.size())) {
            throw InputError((annotation_scene_dir / "scene_gt_info.json").string(), std::to_string(im_id),
                             "an entry for gt index " + std::to_string(info.gt_index));
          }
          const GtInfo& visibility = gt_info->second[info.gt_index];
          const GtPose& pose = gt->second[info.gt_index];
          episode.frames.push_back(GtFrame{im_id, pose.cam_from_obj, visibility.visib_fract, visibility.bbox_visib,
                                           pose.file_translation_mm});
        }
        truth.episodes.push_back(std::move(episode));
      }
      for (const LostReappearEvent& info : episodes.events) {
        truth.events.push_back(GtEvent{scene_id, family.name, info});
      }
    }
  }
  return truth;
}

void WriteScoringContext(const GroundTruth& truth, const fs::path& path) {
  nlohmann::ordered_json document;
  document["families"] = truth.families;
  nlohmann::ordered_json objects = nlohmann::ordered_json::object();
  for (const auto& [obj_id, info] : truth.objects) {
    objects[std::to_string(obj_id)] = {{"name", info.name}, {"family", info.family}};
  }
  document["objects"] = objects;
  nlohmann::ordered_json events = nlohmann::ordered_json::array();
  for (const GtEvent& event : truth.events) {
    events.push_back({{"scene_id", event.scene_id},
                      {"family", event.family},
                      {"event_id", event.info.event_id},
                      {"obj_id", event.info.obj_id},
                      {"gt_index", event.info.gt_index},
                      {"episode_id", event.info.episode_id},
                      {"last_visible_image", event.info.last_visible_image},
                      {"reappear_image", event.info.reappear_image},
                      {"kind", EventKindName(event.info.kind)}});
  }
  document["events"] = events;
  WriteJsonFile(nlohmann::json(document), path);
}

GroundTruth ReadScoringContext(const fs::path& path) {
  const nlohmann::json document = ReadJsonFile(path);
  const std::string file = path.string();
  const JsonReader root(document, file);
  root.RejectUnknownKeys({"families", "objects", "events"});
  GroundTruth truth;
  for (size_t i = 0; i < root["families"].Size(); ++i) truth.families.push_back(root["families"][i].String());
  root["objects"].ExpectObject();
  for (const auto& item : document["objects"].items()) {
    const JsonReader entry = root["objects"][item.key()];
    entry.RejectUnknownKeys({"name", "family"});
    const std::optional<int> obj_id = ParseDecimalId(item.key());
    if (!obj_id || *obj_id <= 0) entry.Fail("expected a positive integer obj_id as key");
    truth.objects[*obj_id] = ObjectInfo{entry["name"].String(), entry["family"].String()};
  }
  const JsonReader events = root["events"];
  for (size_t i = 0; i < events.Size(); ++i) {
    const JsonReader entry = events[i];
    entry.RejectUnknownKeys({"scene_id", "family", "event_id", "obj_id", "gt_index", "episode_id",
                             "last_visible_image", "reappear_image", "kind"});
    GtEvent event;
    event.scene_id = entry["scene_id"].Int();
    event.family = entry["family"].String();
    event.info.event_id = entry["event_id"].Int();
    event.info.obj_id = entry["obj_id"].Int();
    event.info.gt_index = entry["gt_index"].Int();
    event.info.episode_id = entry["episode_id"].Int();
    event.info.last_visible_image = entry["last_visible_image"].Int();
    event.info.reappear_image = entry["reappear_image"].Int();
    event.info.kind = ParseEventKind(entry["kind"].String(), file, entry["kind"].path());
    truth.events.push_back(event);
  }
  return truth;
}

}  // namespace rrbench::metrics
