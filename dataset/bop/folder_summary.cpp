#include "dataset/bop/folder_summary.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <regex>
#include <set>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/core/mesh_io.h"
#include "dataset/bop/motion_profile.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/input_error.h"
#include "dataset/bop/results_io.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

bool IsSceneFolder(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error) &&
         (fs::exists(path / "scene_camera.json", error) || fs::exists(path / "scene_gt.json", error));
}

bool IsSceneName(const std::string& name) {
  return name.size() == 6 && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<fs::path> SceneFoldersIn(const fs::path& path) {
  std::vector<fs::path> scenes;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(path, error)) {
    if (IsSceneName(entry.path().filename().string()) && IsSceneFolder(entry.path())) scenes.push_back(entry.path());
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

int CountFiles(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return 0;
  int count = 0;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && !name.empty() && name[0] != '.') ++count;
  }
  return count;
}

Json SummarizeScene(const fs::path& path) {
  const BopScene scene = ReadBopScene(path);
  Json summary;
  summary["kind"] = "scene";
  summary["path"] = path.string();
  summary["frames"] = scene.cameras.size();
  summary["rotations_projected"] = scene.rotations_projected;
  if (!scene.cameras.empty()) {
    summary["first_image"] = scene.cameras.begin()->first;
    summary["last_image"] = scene.cameras.rbegin()->first;
    const Intrinsics& intrinsics = scene.cameras.begin()->second.intrinsics;
    summary["image_size"] = {intrinsics.width, intrinsics.height};
  }
  std::map<int, std::pair<int, int>> objects;  // obj_id -> (frames with gt, max instances)
  size_t instances = 0;
  for (const auto& [image_id, poses] : scene.gt) {
    std::map<int, int> per_image;
    for (const GtPose& pose : poses) ++per_image[pose.obj_id];
    for (const auto& [obj_id, count] : per_image) {
      objects[obj_id].first += 1;
      objects[obj_id].second = std::max(objects[obj_id].second, count);
    }
    instances += poses.size();
  }
  Json object_list = Json::array();
  for (const auto& [obj_id, counts] : objects) {
    object_list.push_back({{"obj_id", obj_id}, {"frames", counts.first}, {"instances", counts.second}});
  }
  summary["objects"] = object_list;
  summary["gt_instances"] = instances;
  summary["has_gt_info"] = !scene.gt_info.empty();
  Json images;
  for (const char* kind : {"rgb", "depth", "mask", "mask_visib"}) images[kind] = CountFiles(path / kind);
  summary["images"] = images;
  std::error_code error;
  if (fs::exists(path / "episodes.json", error)) {
    const SceneEpisodes episodes = ReadSceneEpisodes(path);
    summary["episodes"] = episodes.episodes.size();
    Json kinds = Json::object();
    for (EventKind kind : {EventKind::kPartialOcclusion, EventKind::kFullOcclusion, EventKind::kOutOfView}) {
      kinds[EventKindName(kind)] = std::count_if(episodes.events.begin(), episodes.events.end(),
                                                 [kind](const LostReappearEvent& event) { return event.kind == kind; });
    }
    summary["events"] = episodes.events.size();
    summary["event_kinds"] = kinds;
  }
  return summary;
}

Json SummarizeBenchmark(const fs::path& path) {
  const BenchmarkInfo info = ReadBenchmarkInfo(path);
  Json summary;
  summary["kind"] = "benchmark";
  summary["path"] = path.string();
  summary["preset"] = info.preset;
  summary["seed"] = info.seed;
  summary["generator_version"] = info.generator_version;
  Json families = Json::array();
  std::set<int> all_objects;
  int total_videos = 0, total_episodes = 0, total_events = 0, total_frames = 0;
  std::map<std::string, int> total_kinds;
  for (const FamilyInfo& family : info.families) {
    std::set<int> objects;
    int videos = 0, episodes = 0, events = 0, frames = 0;
    std::map<std::string, int> kinds;
    for (int scene_id : family.scene_ids) {
      const fs::path scene_dir = path / family.name / BopIdName(scene_id);
      if (!IsSceneFolder(scene_dir)) {
        throw InputError((path / "benchmark.json").string(), family.name + ".scene_ids",
                         "expected scene folder " + scene_dir.string() + " (missing)");
      }
      const BopScene scene = ReadBopScene(scene_dir);
      const SceneEpisodes scene_episodes = ReadSceneEpisodes(scene_dir);
      ++videos;
      frames += static_cast<int>(scene.cameras.size());
      episodes += static_cast<int>(scene_episodes.episodes.size());
      events += static_cast<int>(scene_episodes.events.size());
      for (const EpisodeInfo& episode : scene_episodes.episodes) objects.insert(episode.obj_id);
      for (const LostReappearEvent& event : scene_episodes.events) ++kinds[EventKindName(event.kind)];
    }
    Json entry;
    entry["family"] = family.name;
    entry["objects"] = objects.size();
    entry["videos"] = videos;
    entry["episodes"] = episodes;
    entry["events"] = events;
    entry["frames"] = frames;
    entry["event_kinds"] = kinds;
    entry["sensor"] = family.sensor;
    families.push_back(entry);
    all_objects.insert(objects.begin(), objects.end());
    total_videos += videos;
    total_episodes += episodes;
    total_events += events;
    total_frames += frames;
    for (const auto& [kind, count] : kinds) total_kinds[kind] += count;
  }
  summary["families"] = families;
  // The models: every PLY must read, so a broken model is found here, not in an evaluation.
  Json models = Json::array();
  std::error_code error;
  if (fs::exists(path / "models" / "models_info.json", error)) {
    for (const auto& [obj_id, model] : ReadModelsInfo(path / "models")) {
      MeshLoadOptions millimetres;
      millimetres.scale_to_metres = 0.001;
      const Mesh mesh = LoadMesh(ModelPath(path / "models", obj_id), millimetres);
      const auto object = info.objects.find(obj_id);
      models.push_back({{"obj_id", obj_id}, {"name", object == info.objects.end() ? "" : object->second.name},
                        {"vertices", mesh.vertices.size()}, {"triangles", mesh.triangles.size()},
                        {"diameter_mm", 1000.0 * model.diameter}});
    }
  }
  summary["models"] = models;
  // Where every asset came from (benchmark.json "assets", written since issue 15): one row per
  // asset, its files joined, so that a run on real meshes says which ones.
  Json assets = Json::array();
  if (info.extra.contains("assets") && info.extra["assets"].is_object()) {
    for (const auto& item : info.extra["assets"].items()) {
      const nlohmann::json& record = item.value();
      Json row;
      row["name"] = item.key();
      row["source"] = record.value("source", "");
      std::string files, hashes, units, up;
      if (record.contains("parts") && record["parts"].is_array()) {
        for (const nlohmann::json& part : record["parts"]) {
          const auto add = [](std::string& list, const std::string& text) { list += (list.empty() ? "" : ", ") + text; };
          add(files, part.value("file", ""));
          add(hashes, part.value("fnv1a", ""));
          add(units, part.value("units", ""));
          add(up, part.value("up_axis", ""));
        }
      }
      row["files"] = files;
      row["fnv1a"] = hashes;
      row["units"] = units;
      row["up_axis"] = up;
      row["yaw_deg"] = record.value("yaw_deg", 0.0);
      row["origin"] = record.value("origin", "");
      assets.push_back(row);
    }
  }
  summary["assets"] = assets;
  summary["total"] = {{"objects", all_objects.size()}, {"videos", total_videos}, {"episodes", total_episodes},
                      {"events", total_events}, {"frames", total_frames}, {"event_kinds", total_kinds}};
  summary["motion_profile"] = BenchmarkMotionProfiles(path, info);
  return summary;
}

Json SummarizeDataset(const fs::path& path) {
  Json summary;
  summary["kind"] = "dataset";
  summary["path"] = path.string();
  Json splits = Json::array();
  std::vector<fs::path> candidates = {path};
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(path, error)) {
    if (entry.is_directory()) candidates.push_back(entry.path());
  }
  std::sort(candidates.begin() + 1, candidates.end());
  for (const fs::path& candidate : candidates) {
    const std::vector<fs::path> scenes = SceneFoldersIn(candidate);
    if (scenes.empty()) continue;
    int frames = 0;
    std::set<int> objects;
    for (const fs::path& scene_dir : scenes) {
      const BopScene scene = ReadBopScene(scene_dir);
      frames += static_cast<int>(scene.cameras.size());
      for (const auto& [image_id, poses] : scene.gt)
        for (const GtPose& pose : poses) objects.insert(pose.obj_id);
    }
    splits.push_back({{"split", candidate == path ? "." : candidate.filename().string()},
                      {"scenes", scenes.size()}, {"frames", frames}, {"objects", objects.size()}});
  }
  if (splits.empty()) {
    throw InputError(path.string(), "", "expected a scene folder, a benchmark, a BOP dataset or a results folder");
  }
  summary["splits"] = splits;
  summary["models"] = CountFiles(path / "models");
  return summary;
}

Json SummarizeResultsFile(const fs::path& path) {
  const std::vector<FrameResult> results =
      path.extension() == ".csv" ? ReadBopResultsCsv(path) : ReadResultsJsonl(path);
  std::set<int> scenes, objects;
  std::set<std::pair<int, int>> images;
  int with_pose = 0;
  double time_sum = 0.0;
  int timed = 0;
  int projected = 0;
  std::map<std::string, int> states;
  // bop_toolkit's average_time_per_image: each image's time (its first row's), averaged over
  // images; unknown (-1) as soon as one row has no time.
  std::map<std::pair<int, int>, double> image_times;
  bool every_row_timed = !results.empty();
  for (const FrameResult& result : results) {
    scenes.insert(result.scene_id);
    objects.insert(result.obj_id);
    images.insert({result.scene_id, result.im_id});
    if (result.cam_from_obj) ++with_pose;
    if (result.rotation_projected) ++projected;
    if (result.time_s >= 0.0) {
      time_sum += result.time_s;
      ++timed;
      image_times.emplace(std::make_pair(result.scene_id, result.im_id), result.time_s);
    } else {
      every_row_timed = false;
    }
    if (!result.state.empty()) ++states[result.state];
  }
  Json entry;
  entry["file"] = path.filename().string();
  entry["format"] = path.extension() == ".csv" ? "bop_csv" : "jsonl";
  entry["rows"] = results.size();
  entry["with_pose"] = with_pose;
  entry["scenes"] = scenes.size();
  entry["images"] = images.size();
  entry["objects"] = objects.size();
  entry["mean_time_ms"] = timed ? 1000.0 * time_sum / timed : -1.0;
  entry["fps"] = timed && time_sum > 0.0 ? timed / time_sum : -1.0;
  double image_time_sum = 0.0;
  for (const auto& [image, seconds] : image_times) image_time_sum += seconds;
  entry["bop_average_time_per_image_s"] = every_row_timed ? image_time_sum / image_times.size() : -1.0;
  entry["rotations_projected"] = projected;
  if (!states.empty()) entry["states"] = states;
  return entry;
}

Json SummarizeResults(const fs::path& path) {
  Json summary;
  summary["kind"] = "results";
  summary["path"] = path.string();
  Json files = Json::array();
  std::vector<fs::path> paths;
  std::error_code error;
  if (fs::is_regular_file(path, error)) {
    paths.push_back(path);
  } else {
    for (const auto& entry : fs::directory_iterator(path, error)) {
      const std::string extension = entry.path().extension().string();
      if (entry.is_regular_file() && (extension == ".csv" || extension == ".jsonl")) paths.push_back(entry.path());
    }
    std::sort(paths.begin(), paths.end());
  }
  for (const fs::path& file : paths) files.push_back(SummarizeResultsFile(file));
  summary["files"] = files;
  return summary;
}

bool HasResultsFiles(const fs::path& path) {
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(path, error)) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && (extension == ".csv" || extension == ".jsonl")) return true;
  }
  return false;
}

std::string Cell(const nlohmann::ordered_json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_float()) {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.2f", value.get<double>());
    return buffer;
  }
  return value.dump();
}

std::string KindsText(const nlohmann::ordered_json& kinds) {
  std::string text;
  for (const auto& item : kinds.items()) {
    text += (text.empty() ? "" : ", ") + item.key() + " " + Cell(item.value());
  }
  return text.empty() ? "-" : text;
}

}  // namespace

nlohmann::ordered_json SummarizeFolder(const fs::path& path) {
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(path.string(), "", "expected an existing folder or file (missing)");
  if (fs::is_regular_file(path, error)) {
    const std::string extension = path.extension().string();
    if (extension == ".csv" || extension == ".jsonl") return SummarizeResults(path);
    throw InputError(path.string(), "", "expected a folder, a BOP results .csv or a per-frame .jsonl");
  }
  if (fs::exists(path / "benchmark.json", error)) return SummarizeBenchmark(path);
  if (IsSceneFolder(path)) return SummarizeScene(path);
  if (HasResultsFiles(path)) return SummarizeResults(path);
  return SummarizeDataset(path);
}

std::string SummaryToMarkdown(const nlohmann::ordered_json& summary) {
  const std::string kind = summary["kind"];
  std::string text;
  if (kind == "scene") {
    text += "# Scene " + Cell(summary["path"]) + "\n\n";
    text += "| field | value |\n|---|---|\n";
    text += "| frames | " + Cell(summary["frames"]) + " |\n";
    text += "| rotations projected | " + Cell(summary["rotations_projected"]) + " |\n";
    if (summary.contains("first_image")) {
      text += "| image ids | " + Cell(summary["first_image"]) + " to " + Cell(summary["last_image"]) + " |\n";
      text += "| image size | " + Cell(summary["image_size"][0]) + "x" + Cell(summary["image_size"][1]) + " |\n";
    }
    text += "| gt instances | " + Cell(summary["gt_instances"]) + " |\n";
    text += "| scene_gt_info.json | " + std::string(summary["has_gt_info"].get<bool>() ? "yes" : "no") + " |\n";
    for (const auto& item : summary["images"].items()) {
      text += "| " + item.key() + " images | " + Cell(item.value()) + " |\n";
    }
    if (summary.contains("episodes")) {
      text += "| episodes | " + Cell(summary["episodes"]) + " |\n";
      text += "| lost-reappear events | " + Cell(summary["events"]) + " (" + KindsText(summary["event_kinds"]) + ") |\n";
    }
    text += "\n| obj_id | frames with gt | instances |\n|---:|---:|---:|\n";
    for (const auto& object : summary["objects"]) {
      text += "| " + Cell(object["obj_id"]) + " | " + Cell(object["frames"]) + " | " + Cell(object["instances"]) + " |\n";
    }
  } else if (kind == "benchmark") {
    text += "# Benchmark " + Cell(summary["path"]) + "\n\n";
    text += "Preset `" + Cell(summary["preset"]) + "`, seed " + Cell(summary["seed"]) + ", generator " +
            Cell(summary["generator_version"]) + ".\n\n";
    text += "| Subset | Obj. | Videos | Episodes | Lost-reappear | Frames | Event kinds |\n";
    text += "|---|---:|---:|---:|---:|---:|---|\n";
    for (const auto& family : summary["families"]) {
      text += "| " + Cell(family["family"]) + " | " + Cell(family["objects"]) + " | " + Cell(family["videos"]) + " | " +
              Cell(family["episodes"]) + " | " + Cell(family["events"]) + " | " + Cell(family["frames"]) + " | " +
              KindsText(family["event_kinds"]) + " |\n";
    }
    const auto& total = summary["total"];
    text += "| **Total** | " + Cell(total["objects"]) + " | " + Cell(total["videos"]) + " | " + Cell(total["episodes"]) +
            " | " + Cell(total["events"]) + " | " + Cell(total["frames"]) + " | " + KindsText(total["event_kinds"]) + " |\n";
    if (!summary["models"].empty()) {
      text += "\n| obj_id | name | vertices | triangles | diameter (mm) |\n|---:|---|---:|---:|---:|\n";
      for (const auto& model : summary["models"]) {
        text += "| " + Cell(model["obj_id"]) + " | " + Cell(model["name"]) + " | " + Cell(model["vertices"]) + " | " +
                Cell(model["triangles"]) + " | " + Cell(model["diameter_mm"]) + " |\n";
      }
    }
    if (summary.contains("assets") && !summary["assets"].empty()) {
      text += "\n| asset | source | files | FNV-1a | units | up | yaw (deg) | origin |\n|---|---|---|---|---|---|---:|---|\n";
      for (const auto& asset : summary["assets"]) {
        const bool procedural = asset["source"] == "procedural";
        text += "| " + Cell(asset["name"]) + " | " + Cell(asset["source"]) + " | " + Cell(asset["files"]) + " | " +
                Cell(asset["fnv1a"]) + " | " + Cell(asset["units"]) + " | " + Cell(asset["up_axis"]) + " | " +
                (procedural ? std::string() : Cell(asset["yaw_deg"])) + " | " + Cell(asset["origin"]) + " |\n";
      }
    }
    if (summary.contains("motion_profile")) {
      text += "\n## Motion profile\n\n" + MotionProfilesToMarkdown(summary["motion_profile"]);
    }
  } else if (kind == "dataset") {
    text += "# BOP dataset " + Cell(summary["path"]) + "\n\n";
    text += "Models: " + Cell(summary["models"]) + " files.\n\n";
    text += "| split | scenes | frames | objects |\n|---|---:|---:|---:|\n";
    for (const auto& split : summary["splits"]) {
      text += "| " + Cell(split["split"]) + " | " + Cell(split["scenes"]) + " | " + Cell(split["frames"]) + " | " +
              Cell(split["objects"]) + " |\n";
    }
  } else {
    text += "# Results " + Cell(summary["path"]) + "\n\n";
    text += "| file | format | rows | with pose | scenes | images | objects | mean ms | FPS | BOP s/image | "
            "rotations projected |\n";
    text += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& file : summary["files"]) {
      text += "| " + Cell(file["file"]) + " | " + Cell(file["format"]) + " | " + Cell(file["rows"]) + " | " +
              Cell(file["with_pose"]) + " | " + Cell(file["scenes"]) + " | " + Cell(file["images"]) + " | " +
              Cell(file["objects"]) + " | " + Cell(file["mean_time_ms"]) + " | " + Cell(file["fps"]) + " | " +
              Cell(file["bop_average_time_per_image_s"]) + " | " + Cell(file["rotations_projected"]) + " |\n";
    }
  }
  return text;
}

}  // namespace rrbench
