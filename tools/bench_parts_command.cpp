// rrbench bench segmenter / bench templates: timings and accuracy of RRTrack's two retrieval
// parts on a generated benchmark's frames, one thread, each frame taken from the ground truth
// of the previous one (these were hidden "[.]" cases of rrbench_tracker_tests before).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/model_info.h"
#include "dataset/core/statistics.h"
#include "tools/command.h"
#include "tracker/core/mask_statistics.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/rrtrack/color_depth_segmenter.h"
#include "tracker/detect/template_bank.h"

namespace rrbench::tools {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Milliseconds(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Options shared by both subcommands.
struct PartsOptions {
  std::string bench;
  int frames = 200;             ///< frames stepped in all (over the episodes in order)
  int frames_per_episode = 40;  ///< from each episode's first image
  bool json = false;
};

/// One episode of the benchmark with what the parts need: its scene, the object's mesh (metres)
/// and info.
struct EpisodeContext {
  fs::path scene_dir;
  const BopScene* scene = nullptr;
  EpisodeInfo episode;
  const Mesh* mesh = nullptr;
  const ModelInfo* info = nullptr;
};

/// Calls `body` for every episode of the benchmark, scene by scene, until it returns false.
void ForEachEpisode(const fs::path& bench, const std::function<bool(const EpisodeContext&)>& body) {
  const BenchmarkInfo benchmark = ReadBenchmarkInfo(bench);
  const std::map<int, ModelInfo> infos = ReadModelsInfo(bench / "models");
  std::map<int, Mesh> meshes;
  for (const FamilyInfo& family : benchmark.families) {
    for (int scene_id : family.scene_ids) {
      EpisodeContext context;
      context.scene_dir = bench / family.name / BopIdName(scene_id);
      const BopScene scene = ReadBopScene(context.scene_dir);
      context.scene = &scene;
      for (const EpisodeInfo& episode : ReadSceneEpisodes(context.scene_dir).episodes) {
        if (!meshes.count(episode.obj_id)) {
          MeshLoadOptions load;
          load.scale_to_metres = 0.001;
          meshes[episode.obj_id] = LoadMesh(ModelPath(bench / "models", episode.obj_id), load);
        }
        context.episode = episode;
        context.mesh = &meshes.at(episode.obj_id);
        context.info = &infos.at(episode.obj_id);
        if (!body(context)) return;
      }
    }
  }
}

const Rigid3d& TruePose(const EpisodeContext& context, int image_id) {
  return context.scene->gt.at(image_id).at(context.episode.gt_index).cam_from_obj;
}

double Iou(const cv::Mat& a, const cv::Mat& b) {
  const int either = cv::countNonZero((a != 0) | (b != 0));
  return either > 0 ? double(cv::countNonZero((a != 0) & (b != 0))) / either : 0.0;
}

nlohmann::ordered_json Summary(const std::vector<double>& values) {
  return {{"count", values.size()}, {"median", Median(values, 0.0)}};
}

void Print(const std::string& title, const nlohmann::ordered_json& report, bool json) {
  if (json) {
    std::cout << report.dump(2) << "\n";
    return;
  }
  std::printf("# rrbench bench %s\n\n%s\n\n| measure | count | median |\n|---|---:|---:|\n", title.c_str(),
              report["setup"].dump().c_str());
  for (const auto& [name, value] : report["measures"].items()) {
    std::printf("| %s | %d | %.3f |\n", name.c_str(), value["count"].get<int>(), value["median"].get<double>());
  }
  for (const auto& [name, value] : report["counts"].items()) std::printf("\n%s: %s", name.c_str(), value.dump().c_str());
  std::printf("\n");
}

/// The segmenter, per frame: Propagate from the previous frame's true pose (render by the mask
/// renderer, `margin_px` search margin) and its IoU with the true visible mask, WriteShortTerm;
/// every tenth frame Search (3 candidates) and WriteLongTerm of the true mask.
nlohmann::ordered_json BenchSegmenter(const PartsOptions& options, double margin_px) {
  std::vector<double> propagate_ms, write_short_ms, search_ms, write_long_ms, iou, search_iou;
  int frames = 0, episodes = 0;
  ForEachEpisode(options.bench, [&](const EpisodeContext& context) {
    const EpisodeInfo& episode = context.episode;
    const cv::Mat first_mask = ReadMask(context.scene_dir, episode.first_image, episode.gt_index, true);
    if (cv::countNonZero(first_mask) == 0) return true;
    const Eigen::Vector3d center = BoundingBox(context.mesh->vertices).center();
    ColorDepthSegmenter segmenter(ReadFrame(context.scene_dir, *context.scene, episode.first_image), first_mask,
                                  ViewDirectionInObj(TruePose(context, episode.first_image), center),
                                  context.info->diameter);
    const MaskRenderer renderer(*context.mesh);
    ++episodes;
    const int last = std::min(episode.last_image, episode.first_image + options.frames_per_episode);
    for (int image_id = episode.first_image + 1; image_id <= last && frames < options.frames; ++image_id) {
      const Frame frame = ReadFrame(context.scene_dir, *context.scene, image_id);
      const cv::Mat truth = ReadMask(context.scene_dir, image_id, episode.gt_index, true);
      const Rigid3d& previous = TruePose(context, image_id - 1);
      const MaskRender predicted = renderer.Render(previous, frame.intrinsics);
      if (predicted.empty()) continue;
      Clock::time_point start = Clock::now();
      const Segmentation observed =
          segmenter.Propagate(frame, predicted, ViewDirectionInObj(previous, center), margin_px);
      propagate_ms.push_back(Milliseconds(start));
      iou.push_back(Iou(observed.mask, truth));
      start = Clock::now();
      segmenter.WriteShortTerm(frame, observed);
      write_short_ms.push_back(Milliseconds(start));
      if (frames % 10 == 0) {
        start = Clock::now();
        const std::vector<Segmentation> candidates = segmenter.Search(frame, 3);
        search_ms.push_back(Milliseconds(start));
        search_iou.push_back(candidates.empty() ? 0.0 : Iou(candidates[0].mask, truth));
        if (cv::countNonZero(truth) > 0) {
          start = Clock::now();
          segmenter.WriteLongTerm(frame, truth, ViewDirectionInObj(TruePose(context, image_id), center));
          write_long_ms.push_back(Milliseconds(start));
        }
      }
      ++frames;
    }
    return frames < options.frames;
  });
  nlohmann::ordered_json report;
  report["setup"] = {{"bench", options.bench}, {"episodes", episodes}, {"frames", frames},
                     {"margin_px", margin_px}, {"threads", 1}};
  report["measures"] = {{"propagate_ms", Summary(propagate_ms)},     {"write_short_term_ms", Summary(write_short_ms)},
                        {"search_ms", Summary(search_ms)},           {"write_long_term_ms", Summary(write_long_ms)},
                        {"propagate_iou", Summary(iou)},             {"search_top1_iou", Summary(search_iou)}};
  report["counts"] = {{"search_top1_iou_above_0.5",
                       std::count_if(search_iou.begin(), search_iou.end(), [](double v) { return v > 0.5; })}};
  return report;
}

/// The template bank: BuildOffline per object (the episode's first camera), and per frame the
/// descriptor of the true visible mask and depth, TopK(5), and the rotation error of the top-1
/// and the best of 5 after viewpoint compensation (not symmetry-aware).
nlohmann::ordered_json BenchTemplates(const PartsOptions& options, const TemplateBankOptions& bank_options) {
  std::vector<double> build_ms, descriptor_ms, topk_ms, top1_deg, top5_deg;
  std::map<int, TemplateBank> banks;
  int frames = 0, top1_within_30 = 0, top5_within_30 = 0;
  ForEachEpisode(options.bench, [&](const EpisodeContext& context) {
    const EpisodeInfo& episode = context.episode;
    if (!banks.count(episode.obj_id)) {
      const Intrinsics& camera = context.scene->cameras.at(episode.first_image).intrinsics;
      const Clock::time_point start = Clock::now();
      banks.emplace(episode.obj_id, TemplateBank::BuildOffline(*context.mesh, camera, bank_options));
      build_ms.push_back(Milliseconds(start));
    }
    const TemplateBank& bank = banks.at(episode.obj_id);
    const int last = std::min(episode.last_image, episode.first_image + options.frames_per_episode);
    for (int image_id = episode.first_image; image_id <= last && frames < options.frames; ++image_id) {
      const Frame frame = ReadFrame(context.scene_dir, *context.scene, image_id);
      const cv::Mat truth = ReadMask(context.scene_dir, image_id, episode.gt_index, true);
      if (cv::countNonZero(truth) == 0) continue;
      Clock::time_point start = Clock::now();
      const Descriptor query = ComputeDescriptor(truth, frame.depth, frame.intrinsics, bank.options());
      descriptor_ms.push_back(Milliseconds(start));
      start = Clock::now();
      const std::vector<TemplateMatch> matches = bank.TopK(query, 5);
      topk_ms.push_back(Milliseconds(start));
      const Eigen::Matrix3d compensation = ViewpointCompensation(frame.intrinsics, MaskBoxCentre(truth));
      const Eigen::Matrix3d& rotation = TruePose(context, image_id).rotation;
      double best = 180.0;
      for (size_t i = 0; i < matches.size(); ++i) {
        const double error = RotationAngle(compensation * matches[i].rotation, rotation) * 180.0 / M_PI;
        if (i == 0) top1_deg.push_back(error);
        best = std::min(best, error);
      }
      if (matches.empty()) continue;
      top5_deg.push_back(best);
      top1_within_30 += top1_deg.back() < 30.0;
      top5_within_30 += best < 30.0;
      ++frames;
    }
    return frames < options.frames;
  });
  nlohmann::ordered_json report;
  report["setup"] = {{"bench", options.bench}, {"objects", banks.size()}, {"frames", frames}, {"threads", 1},
                     {"templates_per_object", banks.empty() ? 0 : banks.begin()->second.size()}};
  report["measures"] = {{"build_offline_ms", Summary(build_ms)},   {"descriptor_ms", Summary(descriptor_ms)},
                        {"top5_ms", Summary(topk_ms)},             {"top1_error_deg", Summary(top1_deg)},
                        {"best_of_5_error_deg", Summary(top5_deg)}};
  report["counts"] = {{"top1_within_30_deg", top1_within_30}, {"top5_within_30_deg", top5_within_30}};
  return report;
}

CLI::App* AddPartsOptions(CLI::App& bench, const std::string& name, const std::string& description,
                          const std::shared_ptr<PartsOptions>& options) {
  CLI::App* command = bench.add_subcommand(name, description);
  command->add_option("--bench", options->bench, "a generated benchmark (e.g. the mini preset)")->required();
  command->add_option("--frames", options->frames, "frames stepped in all")->capture_default_str()->check(CLI::Range(1, 1000000));
  command->add_option("--frames-per-episode", options->frames_per_episode, "from each episode's first image")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  command->add_flag("--json", options->json, "print JSON instead of Markdown");
  return command;
}

}  // namespace

void AddBenchSegmenterSubcommand(CLI::App& bench, Action& run) {
  auto options = std::make_shared<PartsOptions>();
  auto margin = std::make_shared<double>(16.0);
  CLI::App* command = AddPartsOptions(
      bench, "segmenter", "Median ms of the colour-depth segmenter's Propagate, Search and memory writes", options);
  command->add_option("--margin", *margin, "Propagate's search margin, pixels")->capture_default_str()->check(CLI::Range(0.0, 10000.0));
  command->callback([&run, options, margin] {
    run = [options, margin] {
      Print("segmenter", BenchSegmenter(*options, *margin), options->json);
      return 0;
    };
  });
}

void AddBenchTemplatesSubcommand(CLI::App& bench, Action& run) {
  auto options = std::make_shared<PartsOptions>();
  auto bank = std::make_shared<TemplateBankOptions>();
  CLI::App* command = AddPartsOptions(
      bench, "templates", "Median ms and retrieval accuracy of the offline template bank", options);
  command->add_option("--offline-n-divides", bank->offline_n_divides, "the bank's geodesic sphere subdivisions")
      ->capture_default_str();
  command->add_option("--offline-inplane-steps", bank->offline_inplane_steps, "in-plane rotations per direction")
      ->capture_default_str();
  command->callback([&run, options, bank] {
    run = [options, bank] {
      bank->Check("--offline-n-divides/--offline-inplane-steps");
      Print("templates", BenchTemplates(*options, *bank), options->json);
      return 0;
    };
  });
}

}  // namespace rrbench::tools
