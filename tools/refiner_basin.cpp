#include "tools/refiner_basin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/random.h"
#include "dataset/core/statistics.h"
#include "metrics/object_models.h"
#include "metrics/pose_error.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench::tools {
namespace {

constexpr double kCorrectDiameters = 0.1;  // ADD-S below 0.1 d is a correct pose (the paper's AR)
const std::vector<double> kVisibilityEdges = {0.1, 0.3, 0.6, 0.9, 1.0 + 1e-9};

std::string BinName(double visib_fract) {
  for (size_t i = 0; i + 1 < kVisibilityEdges.size(); ++i) {
    if (visib_fract < kVisibilityEdges[i + 1]) {
      char name[32];
      std::snprintf(name, sizeof(name), "[%.1f, %.1f%s", kVisibilityEdges[i], std::min(1.0, kVisibilityEdges[i + 1]),
                    i + 2 == kVisibilityEdges.size() ? "]" : ")");
      return name;
    }
  }
  return "";
}

/// The constant-velocity extrapolation a tracker would make from two consecutive poses:
/// the motion from t-2 to t-1 (in the camera frame) applied once more.
Rigid3d ConstantVelocity(const Rigid3d& before_previous, const Rigid3d& previous) {
  const Rigid3d step = previous * before_previous.Inverse();
  return step * previous;
}

std::string PerturbationName(double degrees, double diameters) {
  char name[64];
  std::snprintf(name, sizeof(name), "perturbed_%gdeg_%gd", degrees, diameters);
  return name;
}

/// Start poses and ADD-S / d of each, collected per (family, bin, start).
struct Accumulator {
  std::vector<double> start_adds_d, refined_adds_d;
};

}  // namespace

void RefinerBasinOptions::Check() const {
  const std::string source = "diagnose refiner";
  if (stride < 1) throw InputError(source, "--stride", "expected an integer >= 1");
  if (max_samples_per_episode < 1) throw InputError(source, "--samples-per-episode", "expected an integer >= 1");
  if (!(min_visib_fract >= 0.0 && min_visib_fract <= 1.0)) {
    throw InputError(source, "min_visib_fract", "expected a number in [0, 1]");
  }
  if (perturbation_degrees.size() != perturbation_diameters.size()) {
    throw InputError(source, "perturbations", "expected as many rotation sizes as translation sizes");
  }
  for (size_t i = 0; i < perturbation_degrees.size(); ++i) {
    if (!(perturbation_degrees[i] >= 0.0) || !(perturbation_diameters[i] >= 0.0)) {
      throw InputError(source, "perturbations", "expected non-negative sizes");
    }
  }
}

RefinerBasinReport RunRefinerBasin(const std::filesystem::path& bench, const RefinerBasinOptions& options,
                                   const std::function<void(int, int)>& progress) {
  options.Check();
  const std::string config_source = "diagnose refiner --config";
  JsonReader(options.config, config_source).RejectUnknownKeys({"refiner", "viewpoint_model", "type"});
  const PoseRefinerOptions refiner_options = PoseRefinerOptions::FromJson(
      options.config.value("refiner", nlohmann::json::object()), config_source + ": refiner");
  refiner_options.Check(config_source + ": refiner");
  const ViewpointModelOptions model_options = ViewpointModelOptions::FromJson(
      options.config.value("viewpoint_model", nlohmann::json::object()), config_source + ": viewpoint_model");

  const BenchmarkInfo info = ReadBenchmarkInfo(bench);
  const std::filesystem::path models_dir = bench / "models";
  std::set<int> obj_ids;
  for (const FamilyInfo& family : info.families) obj_ids.insert(family.obj_ids.begin(), family.obj_ids.end());
  const std::map<int, metrics::ObjectModel> points = metrics::LoadObjectModels(models_dir, obj_ids, {});

  std::vector<std::string> starts = {"truth", "previous_truth", "constant_velocity"};
  for (size_t i = 0; i < options.perturbation_degrees.size(); ++i) {
    starts.push_back(PerturbationName(options.perturbation_degrees[i], options.perturbation_diameters[i]));
  }

  struct EpisodeRef {
    std::string family;
    std::filesystem::path scene_dir;
    int scene_id;
    EpisodeInfo episode;
  };
  std::vector<EpisodeRef> episodes;
  for (const FamilyInfo& family : info.families) {
    for (int scene_id : family.scene_ids) {
      const std::filesystem::path scene_dir = bench / family.name / BopIdName(scene_id);
      for (const EpisodeInfo& episode : ReadSceneEpisodes(scene_dir).episodes) {
        episodes.push_back({family.name, scene_dir, scene_id, episode});
      }
    }
  }

  std::map<int, std::shared_ptr<const ViewpointModel>> viewpoint_models;
  std::map<std::tuple<std::string, std::string, std::string>, Accumulator> cells;
  RefinerBasinReport report;
  report.bench = bench;
  std::map<std::filesystem::path, BopScene> scenes;
  for (size_t e = 0; e < episodes.size(); ++e) {
    const EpisodeRef& ref = episodes[e];
    const EpisodeInfo& episode = ref.episode;
    if (!scenes.count(ref.scene_dir)) scenes = {{ref.scene_dir, ReadBopScene(ref.scene_dir)}};
    const BopScene& scene = scenes.at(ref.scene_dir);
    if (scene.gt_info.empty()) {
      throw InputError((ref.scene_dir / "scene_gt_info.json").string(), "", "expected this file (visib_fract)");
    }
    if (!viewpoint_models.count(episode.obj_id)) {
      MeshLoadOptions load;
      load.scale_to_metres = 0.001;
      const Mesh mesh = LoadMesh(ModelPath(models_dir, episode.obj_id), load);
      viewpoint_models[episode.obj_id] = std::make_shared<const ViewpointModel>(
          options.cache.empty()
              ? ViewpointModel::Build(mesh, model_options)
              : LoadOrBuildViewpointModel(mesh, model_options,
                                          options.cache / ("obj_" + std::to_string(episode.obj_id) + "_" +
                                                           std::to_string(MeshHash(mesh)) + ".vpm")));
    }
    const metrics::ObjectModel& object = points.at(episode.obj_id);
    PoseRefiner refiner(viewpoint_models.at(episode.obj_id), object.diameter, refiner_options);
    refiner.InitializeAppearance(ReadFrame(ref.scene_dir, scene, episode.first_image),
                                 ReadMask(ref.scene_dir, episode.first_image, episode.gt_index, true));
    ++report.episodes;

    auto truth_at = [&](int image_id) -> const Rigid3d* {
      const auto it = scene.gt.find(image_id);
      if (it == scene.gt.end() || episode.gt_index >= static_cast<int>(it->second.size())) return nullptr;
      return &it->second[episode.gt_index].cam_from_obj;
    };
    int samples = 0;
    for (int image_id = episode.first_image + 2; image_id <= episode.last_image; image_id += options.stride) {
      if (samples >= options.max_samples_per_episode) break;
      const Rigid3d* truth = truth_at(image_id);
      const Rigid3d* previous = truth_at(image_id - 1);
      const Rigid3d* before_previous = truth_at(image_id - 2);
      const auto info_it = scene.gt_info.find(image_id);
      if (!truth || !previous || !before_previous || info_it == scene.gt_info.end() ||
          episode.gt_index >= static_cast<int>(info_it->second.size())) {
        continue;
      }
      const double visib_fract = info_it->second[episode.gt_index].visib_fract;
      if (visib_fract < options.min_visib_fract) continue;
      ++samples;
      // The colour model a perfect tracker holds: updated at the previous frame's truth.
      refiner.UpdateAppearance(ReadFrame(ref.scene_dir, scene, image_id - 1), *previous);
      const Frame frame = ReadFrame(ref.scene_dir, scene, image_id);

      std::vector<Rigid3d> start_poses = {*truth, *previous, ConstantVelocity(*before_previous, *previous)};
      Rng rng(DeriveSeed(options.seed, (uint64_t(ref.scene_id) << 40) ^ (uint64_t(episode.episode_id) << 24) ^
                                           uint64_t(image_id)));
      for (size_t i = 0; i < options.perturbation_degrees.size(); ++i) {
        const Eigen::Matrix3d turn =
            AxisAngleRotation(rng.UnitVector(), options.perturbation_degrees[i] * M_PI / 180.0);
        const Eigen::Vector3d shift = options.perturbation_diameters[i] * object.diameter * rng.UnitVector();
        start_poses.emplace_back(truth->rotation * turn, truth->translation + shift);
      }
      const std::string bin = BinName(visib_fract);
      for (size_t s = 0; s < starts.size(); ++s) {
        const RefineResult refined = refiner.Refine(frame, start_poses[s]);
        const double start_error = metrics::AddS(object.points, *truth, start_poses[s]) / object.diameter;
        const double refined_error = metrics::AddS(object.points, *truth, refined.cam_from_obj) / object.diameter;
        for (const std::string& family : {ref.family, std::string("all")}) {
          for (const std::string& b : {std::string("all"), bin}) {
            Accumulator& cell = cells[{family, b, starts[s]}];
            cell.start_adds_d.push_back(start_error);
            cell.refined_adds_d.push_back(refined_error);
          }
        }
      }
    }
    report.samples += samples;
    if (progress) progress(static_cast<int>(e + 1), static_cast<int>(episodes.size()));
  }

  // Families in benchmark order then "all"; bins "all" then ascending; starts in order.
  std::vector<std::string> families;
  for (const FamilyInfo& family : info.families) families.push_back(family.name);
  families.push_back("all");
  std::vector<std::string> bins = {"all"};
  for (size_t i = 0; i + 1 < kVisibilityEdges.size(); ++i) bins.push_back(BinName(kVisibilityEdges[i]));
  for (const std::string& family : families) {
    for (const std::string& bin : bins) {
      for (const std::string& start : starts) {
        const auto it = cells.find({family, bin, start});
        if (it == cells.end()) continue;
        const Accumulator& values = it->second;
        RefinerBasinCell cell;
        cell.family = family;
        cell.visib_bin = bin;
        cell.start = start;
        cell.frames = static_cast<int>(values.refined_adds_d.size());
        for (size_t i = 0; i < values.refined_adds_d.size(); ++i) {
          cell.start_correct += values.start_adds_d[i] < kCorrectDiameters;
          cell.refined_correct += values.refined_adds_d[i] < kCorrectDiameters;
        }
        cell.median_start_adds_d = Median(values.start_adds_d);
        cell.median_refined_adds_d = Median(values.refined_adds_d);
        report.cells.push_back(cell);
      }
    }
  }
  return report;
}

nlohmann::ordered_json RefinerBasinReport::ToJson() const {
  nlohmann::ordered_json json;
  json["bench"] = bench.string();
  json["episodes"] = episodes;
  json["samples"] = samples;
  json["correct_below_diameters"] = kCorrectDiameters;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const RefinerBasinCell& cell : cells) {
    rows.push_back({{"family", cell.family},
                    {"visib_bin", cell.visib_bin},
                    {"start", cell.start},
                    {"frames", cell.frames},
                    {"start_correct", cell.start_correct},
                    {"refined_correct", cell.refined_correct},
                    {"refined_correct_share", cell.frames ? double(cell.refined_correct) / cell.frames : 0.0},
                    {"median_start_adds_d", cell.median_start_adds_d},
                    {"median_refined_adds_d", cell.median_refined_adds_d}});
  }
  json["cells"] = rows;
  return json;
}

std::string RefinerBasinReport::ToMarkdown() const {
  std::ostringstream out;
  char line[256];
  auto percent = [](int part, int whole) { return whole ? 100.0 * part / whole : 0.0; };
  out << "# Refiner basin and precision\n\n" << bench.string() << ": " << episodes << " episodes, " << samples
      << " sampled frames (visib_fract >= 0.1), each refined from every start. A pose is correct below 0.1 d "
         "ADD-S.\n\n";
  out << "| family | start | frames | start correct % | refined correct % | median ADD-S/d start | median ADD-S/d "
         "refined |\n|---|---|---:|---:|---:|---:|---:|\n";
  for (const RefinerBasinCell& cell : cells) {
    if (cell.visib_bin != "all") continue;
    std::snprintf(line, sizeof(line), "| %s | %s | %d | %.1f | %.1f | %.3f | %.3f |\n", cell.family.c_str(),
                  cell.start.c_str(), cell.frames, percent(cell.start_correct, cell.frames),
                  percent(cell.refined_correct, cell.frames), cell.median_start_adds_d, cell.median_refined_adds_d);
    out << line;
  }
  out << "\nBy visibility (refined correct %, median ADD-S/d refined):\n\n"
         "| family | visib_fract | frames | truth | previous_truth | constant_velocity |\n"
         "|---|---|---:|---:|---:|---:|\n";
  std::map<std::pair<std::string, std::string>, std::map<std::string, const RefinerBasinCell*>> by_bin;
  std::vector<std::pair<std::string, std::string>> order;
  for (const RefinerBasinCell& cell : cells) {
    if (cell.visib_bin == "all") continue;
    const auto key = std::make_pair(cell.family, cell.visib_bin);
    if (!by_bin.count(key)) order.push_back(key);
    by_bin[key][cell.start] = &cell;
  }
  for (const auto& key : order) {
    const auto& row = by_bin.at(key);
    out << "| " << key.first << " | " << key.second << " | " << row.begin()->second->frames;
    for (const char* start : {"truth", "previous_truth", "constant_velocity"}) {
      const auto it = row.find(start);
      if (it == row.end()) {
        out << " | –";
        continue;
      }
      std::snprintf(line, sizeof(line), " | %.1f (%.3f)", percent(it->second->refined_correct, it->second->frames),
                    it->second->median_refined_adds_d);
      out << line;
    }
    out << " |\n";
  }
  return out.str();
}

}  // namespace rrbench::tools
