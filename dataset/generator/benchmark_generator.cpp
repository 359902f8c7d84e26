#include "dataset/generator/benchmark_generator.h"

#include <algorithm>
#include <chrono>
#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "dataset/core/atomic_file.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/annotation/scene_annotation.h"
#include "dataset/generator/contact_sheet.h"
#include "dataset/bop/episodes.h"
#include "dataset/engine/generator.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/core/mesh_io.h"
#include "dataset/bop/motion_profile.h"
#include "dataset/core/random.h"
#include "dataset/scenarios/scenario_builder.h"

#ifndef RRBENCH_VERSION
#define RRBENCH_VERSION "unknown"
#endif

namespace rrbench {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarker = ".rrbench_generation.json";

struct PlannedVideo {
  int family = 0;
  int scene_id = 0;
  fs::path scene_dir;
  VideoBuild build;
};

// Refuses an output folder that holds anything but an earlier run of the same preset and seed.
void ClaimOutput(const fs::path& out, const std::string& preset, uint64_t seed) {
  std::error_code error;
  const nlohmann::json marker = {{"preset", preset}, {"seed", seed}};
  if (fs::exists(out, error)) {
    if (!fs::is_directory(out, error)) throw InputError(out.string(), "", "expected a folder for the benchmark (it is a file)");
    // Empty, or holding only temporaries (TemporarySiblingPath's .<name>.tmp.<pid>.<n>: the
    // write probe or the marker of a shard of the same array job, which claim the folder at once).
    bool empty = true;
    for (const fs::directory_entry& entry : fs::directory_iterator(out, error)) {
      const std::string name = entry.path().filename().string();
      if (name.empty() || name[0] != '.' || name.find(".tmp.") == std::string::npos) empty = false;
    }
    if (!empty && !fs::exists(out / kMarker, error)) {
      // A concurrent shard may be renaming its marker into place right now.
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (!empty) {
      const fs::path marker_path = out / kMarker;
      const std::string expectation = "expected a missing or empty folder, or an earlier generation of preset '" +
                                      preset + "' with seed " + std::to_string(seed) + " to resume";
      if (!fs::exists(marker_path, error)) throw InputError(out.string(), "", expectation + " (this folder holds other files)");
      const nlohmann::json found = ReadJsonFile(marker_path);
      if (found != marker) throw InputError(out.string(), "", expectation + " (found " + found.dump() + ")");
      return;
    }
  }
  WriteFileAtomically(out / kMarker, marker.dump() + "\n");
}

/// Every video of the preset planned (cheap, deterministic): scene ids count up from 1 through
/// the families in order, each video's seed derived from the benchmark seed and its scene id (and
/// its variant, when it has one).
std::vector<PlannedVideo> PlanVideos(const Preset& preset, const fs::path& out, uint64_t seed, AssetLibrary& assets) {
  std::vector<PlannedVideo> videos;
  int scene_id = 1;
  for (size_t family = 0; family < preset.families.size(); ++family) {
    const PresetFamily& entry = preset.families[family];
    for (const VideoSpec& spec : entry.videos) {
      PlannedVideo video;
      video.family = static_cast<int>(family);
      video.scene_id = scene_id;
      video.scene_dir = out / entry.script.family / BopIdName(scene_id);
      uint64_t video_seed = DeriveSeed(seed, static_cast<uint64_t>(scene_id));
      if (spec.variant > 0) video_seed = DeriveSeed(video_seed, static_cast<uint64_t>(spec.variant));
      video.build = BuildVideo(entry.script, spec, video_seed, assets);
      videos.push_back(std::move(video));
      ++scene_id;
    }
  }
  assets.CheckNothingIgnored();
  return videos;
}

/// The relative cost of rendering a video: frames x exposure passes x (1 + objects / 4).
double RenderCost(const SceneDescription& description) {
  const RgbParameters& rgb = description.sensor.rgb;
  const int passes = 1 + (rgb.exposure_s > 0.0 && rgb.motion_blur_samples > 1 ? rgb.motion_blur_samples - 1 : 0);
  return static_cast<double>(description.frame_count()) * passes * (1.0 + 0.25 * description.objects.size());
}

/// Renders the planned videos, `options.jobs` at a time, reporting progress per frame and video.
void RenderVideos(const std::vector<PlannedVideo>& videos, const GenerateOptions& options) {
  GenerateProgress progress;
  progress.videos_total = static_cast<int>(videos.size());
  for (const PlannedVideo& video : videos) progress.frames_total += video.build.description.frame_count();
  std::mutex progress_mutex;
  auto report = [&](bool video_done) {
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (video_done) {
      ++progress.videos_done;
    } else {
      ++progress.frames_done;
    }
    if (options.progress) options.progress(progress);
  };

  const int jobs = std::max(1, std::min(options.jobs, static_cast<int>(videos.size())));
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  // Longest first (each video's bytes do not depend on the order): with the mini preset's three
  // videos on two jobs, taking them in scene order left the drone to start last.
  std::vector<size_t> order(videos.size());
  std::vector<double> cost(videos.size());
  for (size_t i = 0; i < videos.size(); ++i) {
    order[i] = i;
    cost[i] = RenderCost(videos[i].build.description);
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  std::atomic<size_t> next{0};
  std::vector<int> incomplete;  // scene ids of videos left unfinished (merge only)
  std::vector<std::exception_ptr> failures(jobs);
  std::vector<std::thread> workers;
  for (int job = 0; job < jobs; ++job) {
    workers.emplace_back([&, job] {
      try {
        for (size_t slot = next++; slot < videos.size(); slot = next++) {
          const PlannedVideo& video = videos[order[slot]];
          GeneratorOptions generator;
          generator.render_threads = std::max(1, static_cast<int>(hardware) / jobs);
          generator.on_frame = [&] { report(false); };
          if (options.merge) generator.max_new_frames = 0;
          const GeneratorReport done = GenerateScene(video.build.description, video.scene_dir, generator);
          if (!done.complete) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            incomplete.push_back(video.scene_id);
          }
          report(true);
        }
      } catch (...) {
        failures[job] = std::current_exception();
      }
    });
  }
  for (std::thread& worker : workers) worker.join();
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  if (!incomplete.empty()) {
    std::sort(incomplete.begin(), incomplete.end());
    std::string list;
    for (int scene_id : incomplete) list += (list.empty() ? "" : ", ") + BopIdName(scene_id);
    throw InputError(videos.front().scene_dir.parent_path().parent_path().string(), "--merge",
                     "every video rendered by its shard before the merge (" + std::to_string(incomplete.size()) +
                         " of " + std::to_string(videos.size()) + " unfinished: scenes " + list +
                         "; rerun their shards)");
  }
}

/// Annotates the rendered videos in scene order, so that episode and event ids count up through
/// the benchmark, and gathers benchmark.json's content; `tracked` gets obj_id -> asset name.
BenchmarkInfo AnnotateVideos(const Preset& preset, uint64_t seed, const std::vector<PlannedVideo>& videos,
                             const GenerateOptions& options, std::map<int, std::string>& tracked) {
  BenchmarkInfo info;
  info.preset = preset.name;
  info.seed = seed;
  info.generator_version = RRBENCH_VERSION;
  info.families.resize(preset.families.size());
  int next_episode = 0, next_event = 0;
  std::map<std::string, int64_t> frames_per_family;
  double max_grasp_error = 0.0;
  for (const PlannedVideo& video : videos) {
    const PresetFamily& entry = preset.families[video.family];
    FamilyInfo& family = info.families[video.family];
    family.name = entry.script.family;
    family.sensor = entry.script.sensor.ToJson();
    family.scene_ids.push_back(video.scene_id);
    const SceneEpisodes episodes = AnnotateScene(video.scene_dir, entry.script.annotation, next_episode, next_event);
    WriteSceneEpisodes(episodes, video.scene_dir);
    ++family.videos;
    family.episodes += static_cast<int>(episodes.episodes.size());
    family.events += static_cast<int>(episodes.events.size());
    frames_per_family[family.name] += video.build.description.frame_count();
    max_grasp_error = std::max(max_grasp_error, video.build.max_grasp_error);
    for (const EpisodeInfo& episode : episodes.episodes) {
      if (std::find(family.obj_ids.begin(), family.obj_ids.end(), episode.obj_id) == family.obj_ids.end()) {
        family.obj_ids.push_back(episode.obj_id);
      }
    }
    const SceneDescription& description = video.build.description;
    for (const SceneObject& object : description.objects) {
      if (object.obj_id <= 0) continue;
      const std::string& name = description.mesh_names[object.mesh];
      const auto existing = tracked.find(object.obj_id);
      if (existing != tracked.end() && existing->second != name) {
        throw InputError(entry.script.source.string(), name, "expected an asset name whose obj_id (" +
                                                                 std::to_string(object.obj_id) + ") differs from " + existing->second);
      }
      tracked[object.obj_id] = name;
      info.objects[object.obj_id] = ObjectInfo{name, family.name};
    }
    if (options.contact_sheets) WriteImageAtomically(video.scene_dir / "contact_sheet.png", MakeContactSheet(video.scene_dir));
  }
  for (FamilyInfo& family : info.families) {
    std::sort(family.obj_ids.begin(), family.obj_ids.end());
    family.extra["frames"] = frames_per_family[family.name];
  }
  info.extra["franka_max_grasp_error_m"] = max_grasp_error;

  return info;
}

/// The models of the tracked objects, in millimetres as BOP keeps them, and models_info.json.
void WriteModels(const std::map<int, std::string>& tracked, AssetLibrary& assets, const fs::path& out) {
  std::map<int, ModelInfo> model_infos;
  const fs::path models_dir = out / "models";
  for (const auto& [obj_id, name] : tracked) {
    const Asset& asset = assets.Get(name);
    const fs::path ply = ModelPath(models_dir, obj_id);
    std::string texture_file;
    if (!asset.mesh.texture.empty()) {
      texture_file = ply.stem().string() + ".png";
      WriteImageAtomically(models_dir / texture_file, asset.mesh.texture);
    }
    WritePly(asset.mesh, ply, texture_file);
    model_infos[obj_id] = ComputeModelInfo(asset.mesh);
  }
  WriteModelsInfo(model_infos, models_dir);
}

}  // namespace

namespace {

AssetLibrary PresetAssets(const Preset& preset, const GenerateOptions& options) {
  AssetLibrary assets(options.assets_dir);
  for (const PresetFamily& family : preset.families) {
    for (const auto& [name, spec] : family.script.asset_files) {
      assets.AddSpec(name, spec, family.script.source.string());
    }
  }
  return assets;
}

/// The planned videos of shard `shard` (AssignShards over RenderCost), in scene order.
std::vector<PlannedVideo> ShardOf(std::vector<PlannedVideo> videos, const Shard& shard) {
  std::vector<double> costs;
  for (const PlannedVideo& video : videos) costs.push_back(RenderCost(video.build.description));
  std::vector<PlannedVideo> mine;
  for (size_t i : UnitsOfShard(costs, shard)) mine.push_back(std::move(videos[i]));
  return mine;
}

}  // namespace

std::vector<int> ShardSceneIds(const Preset& preset, const GenerateOptions& options, const Shard& shard) {
  AssetLibrary assets = PresetAssets(preset, options);
  std::vector<int> ids;
  for (const PlannedVideo& video : ShardOf(PlanVideos(preset, "", options.seed.value_or(preset.seed), assets), shard)) {
    ids.push_back(video.scene_id);
  }
  return ids;
}

std::vector<int> GenerateBenchmarkShard(const Preset& preset, const fs::path& out, const GenerateOptions& options,
                                        const Shard& shard) {
  const uint64_t seed = options.seed.value_or(preset.seed);
  AssetLibrary assets = PresetAssets(preset, options);
  const std::vector<PlannedVideo> videos = ShardOf(PlanVideos(preset, out, seed, assets), shard);
  ClaimOutput(out, preset.name, seed);
  GenerateOptions render = options;
  render.merge = false;
  if (!videos.empty()) RenderVideos(videos, render);
  std::vector<int> ids;
  for (const PlannedVideo& video : videos) ids.push_back(video.scene_id);
  return ids;
}

BenchmarkInfo GenerateBenchmark(const Preset& preset, const fs::path& out, const GenerateOptions& options) {
  const uint64_t seed = options.seed.value_or(preset.seed);
  AssetLibrary assets = PresetAssets(preset, options);
  const std::vector<PlannedVideo> videos = PlanVideos(preset, out, seed, assets);
  if (options.merge && !fs::exists(out / kMarker)) {
    throw InputError(out.string(), "--merge", "a folder the shards of this preset generated into");
  }
  ClaimOutput(out, preset.name, seed);
  RenderVideos(videos, options);
  std::map<int, std::string> tracked;  // obj_id -> asset name
  BenchmarkInfo info = AnnotateVideos(preset, seed, videos, options, tracked);
  const nlohmann::ordered_json profiles = ComputeMotionProfiles(out, info);
  for (FamilyInfo& family : info.families) family.extra["motion_profile"] = profiles.at(family.name);
  WriteModels(tracked, assets, out);
  info.extra["assets"] = assets.Records();  // where every asset came from: procedural, or files with hashes
  WriteBenchmarkInfo(info, out);
  return info;
}

}  // namespace rrbench
