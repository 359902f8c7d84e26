// rrbench bench refine: median milliseconds per frame of the pose refiner and the mask renderer.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/render/embree_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/model_info.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/core/statistics.h"
#include "dataset/core/random.h"
#include "dataset/render/renderer.h"
#include "dataset/render/sensor_model.h"
#include "tools/command.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/refine/ranker.h"

namespace rrbench::tools {
namespace {

using Clock = std::chrono::steady_clock;

/// Empty lists report 0 ("not measured").
double Median(const std::vector<double>& values) { return rrbench::Median(values, 0.0); }

double Milliseconds(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Timings of tracking steps: refine from a pose, update the colour model, render, rank.
struct StepTimings {
  std::vector<double> refine_ms, mask_ms, rank_ms, update_ms, iterations;
  std::vector<double> translation_error_mm, rotation_error_deg;  // against the frame's truth
  std::map<std::string, std::vector<double>> stages;
  int converged = 0;

  void Step(const Frame& frame, const Rigid3d& initial, PoseRefiner& refiner,
            const MaskRenderer& mask_renderer, const Ranker& ranker, const Rigid3d& truth) {
    Clock::time_point start = Clock::now();
    const RefineResult result = refiner.Refine(frame, initial);
    refine_ms.push_back(Milliseconds(start));
    translation_error_mm.push_back(1e3 * (result.cam_from_obj.translation - truth.translation).norm());
    rotation_error_deg.push_back(RotationAngle(result.cam_from_obj.rotation, truth.rotation) * 180.0 / M_PI);
    for (const auto& [stage, ms] : result.stage_ms) stages[stage].push_back(ms);
    iterations.push_back(result.iterations);
    converged += result.converged;
    start = Clock::now();
    refiner.UpdateAppearance(frame, result.cam_from_obj);
    update_ms.push_back(Milliseconds(start));
    start = Clock::now();
    const MaskRender render = mask_renderer.Render(result.cam_from_obj, frame.intrinsics);
    mask_ms.push_back(Milliseconds(start));
    start = Clock::now();
    ranker.Score(frame, render, refiner.histograms());
    rank_ms.push_back(Milliseconds(start));
  }
};

/// Steps over the frames of a generated benchmark: each frame refined from the previous
/// frame's ground-truth pose (a tracker's step at the benchmark's real inter-frame motion).
void TimeBenchmark(const std::filesystem::path& bench, int max_frames, int frames_per_episode,
                   StepTimings& timings, nlohmann::ordered_json& setup) {
  const BenchmarkInfo info = ReadBenchmarkInfo(bench);
  const std::map<int, ModelInfo> infos = ReadModelsInfo(bench / "models");
  std::map<int, std::shared_ptr<const ViewpointModel>> models;
  std::map<int, Mesh> meshes;
  double build_ms = 0.0;
  int64_t triangles = 0, episodes = 0;
  for (const FamilyInfo& family : info.families) {
    for (int scene_id : family.scene_ids) {
      const std::filesystem::path scene_dir = bench / family.name / BopIdName(scene_id);
      const BopScene scene = ReadBopScene(scene_dir);
      for (const EpisodeInfo& episode : ReadSceneEpisodes(scene_dir).episodes) {
        if (static_cast<int>(timings.refine_ms.size()) >= max_frames) break;
        if (!models.count(episode.obj_id)) {
          MeshLoadOptions load;
          load.scale_to_metres = 0.001;
          meshes[episode.obj_id] = LoadMesh(ModelPath(bench / "models", episode.obj_id), load);
          const Clock::time_point start = Clock::now();
          models[episode.obj_id] = std::make_shared<const ViewpointModel>(
              ViewpointModel::Build(meshes[episode.obj_id], ViewpointModelOptions{}));
          build_ms += Milliseconds(start);
        }
        const double diameter = infos.at(episode.obj_id).diameter;
        PoseRefiner refiner(models[episode.obj_id], diameter);
        const MaskRenderer mask_renderer(meshes[episode.obj_id]);
        const Ranker ranker(diameter);
        refiner.InitializeAppearance(ReadFrame(scene_dir, scene, episode.first_image),
                                     ReadMask(scene_dir, episode.first_image, episode.gt_index, true));
        ++episodes;
        triangles += meshes[episode.obj_id].triangles.size();
        const int last = std::min(episode.last_image, episode.first_image + frames_per_episode);
        for (int image_id = episode.first_image + 1; image_id <= last; ++image_id) {
          if (static_cast<int>(timings.refine_ms.size()) >= max_frames) break;
          if (!scene.cameras.count(image_id) || !scene.cameras.count(image_id - 1)) continue;
          const Rigid3d previous = scene.gt.at(image_id - 1).at(episode.gt_index).cam_from_obj;
          timings.Step(ReadFrame(scene_dir, scene, image_id), previous, refiner, mask_renderer, ranker,
                       scene.gt.at(image_id).at(episode.gt_index).cam_from_obj);
        }
      }
    }
  }
  setup["bench"] = bench.string();
  setup["episodes"] = episodes;
  setup["mean_triangles"] = episodes > 0 ? double(triangles) / episodes : 0.0;
  setup["viewpoint_model_build_ms_total"] = build_ms;
}

}  // namespace

void AddBenchRefineSubcommand(CLI::App& bench, Action& run) {
  struct Options {
    bool json = false;
    int frames = 100;
    int slices = 32;
    std::string sensor = "tof";
    uint64_t seed = 1;
    std::string bench;
    int frames_per_episode = 20;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = bench.add_subcommand(
      "refine", "Median ms per frame of the pose refiner and the mask renderer, per stage");
  command->add_flag("--json", options->json, "print JSON instead of Markdown");
  command->add_option("--frames", options->frames, "tracking steps timed")->capture_default_str()->check(CLI::Range(5, 100000));
  command->add_option("--slices", options->slices, "ellipsoid segments n (2 n (n - 1) triangles; 32 = 1,984)")
      ->capture_default_str()
      ->check(CLI::Range(3, 100000));
  command->add_option("--sensor", options->sensor, "perfect, tof or stereo")->capture_default_str();
  command->add_option("--seed", options->seed, "motion and noise seed")->capture_default_str();
  command->add_option("--bench", options->bench,
                      "time on a generated benchmark's frames instead (e.g. the mini preset)");
  command->add_option("--frames-per-episode", options->frames_per_episode, "with --bench")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->footer(
      "A 640x480 RGB-D sequence of a labelled ellipsoid (1,984 triangles) moving 1 cm and 3 degrees\n"
      "per frame in front of a wall, rendered and passed through the sensor model; each frame is\n"
      "refined from the previous frame's ground truth, as a tracker's step. One thread throughout.");
  command->callback([&run, options] {
    run = [options] {
      StepTimings timings;
      nlohmann::ordered_json setup;
      if (!options->bench.empty()) {
        TimeBenchmark(options->bench, options->frames, options->frames_per_episode, timings, setup);
      } else {
        // An ellipsoid with three different axes: no continuous symmetry, so the rotation error
      // means something; 32 x 32 segments give 1,984 triangles.
      Mesh mesh = MakeUvSphere(1.0, options->slices, options->slices);
      for (Eigen::Vector3d& v : mesh.vertices) v = v.cwiseProduct(Eigen::Vector3d(0.07, 0.045, 0.03));
      ComputeVertexNormals(mesh);
        Material material;
        material.procedural.kind = ProceduralTexture::Kind::kLabel;
        material.procedural.color_a = {0.9, 0.85, 0.2};
        material.procedural.color_b = {0.6, 0.1, 0.1};
        material.procedural.label_height = 0.03;
        EmbreeSceneOptions scene_options;
        scene_options.thread_count = 1;
        EmbreeScene scene(scene_options);
        const int mesh_index = scene.AddMesh(mesh, "ellipsoid");
        const int object = scene.AddInstance(mesh_index, 1, material);
        const int wall = scene.AddInstance(scene.AddMesh(MakePlane(6.0, 6.0, 1), "wall"), 0, Material{});
        scene.SetPose(wall, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI), Eigen::Vector3d(0, 0, 1.2)));
        RendererOptions renderer_options;
        renderer_options.thread_count = 1;
        const Renderer renderer(scene, renderer_options);
        Intrinsics camera;
        camera.width = 640;
        camera.height = 480;
        camera.fx = camera.fy = 600.0;
        camera.cx = 319.5;
        camera.cy = 239.5;
        SensorModel sensor = SensorModel::FromJson({{"type", options->sensor}}, "--sensor");

        ViewpointModelOptions model_options;
        const Clock::time_point build_start = Clock::now();
        auto model = std::make_shared<const ViewpointModel>(ViewpointModel::Build(mesh, model_options));
        const double build_ms = Milliseconds(build_start);
        const ModelInfo info = ComputeModelInfo(mesh);
        PoseRefiner refiner(model, info.diameter);
        MaskRenderer mask_renderer(mesh);
        Ranker ranker(info.diameter);

        Rng rng(options->seed);
        Rigid3d pose(rng.UniformRotation(), Eigen::Vector3d(0, 0, 0.6));
        for (int frame_index = 0; frame_index <= options->frames; ++frame_index) {
          const Rigid3d previous = pose;
          pose = Rigid3d(pose.rotation * AxisAngleRotation(rng.UnitVector(), 3.0 * M_PI / 180.0),
                         Eigen::Vector3d(std::clamp(pose.translation.x() + rng.Uniform(-0.01, 0.01), -0.1, 0.1),
                                         std::clamp(pose.translation.y() + rng.Uniform(-0.01, 0.01), -0.08, 0.08),
                                         std::clamp(pose.translation.z() + rng.Uniform(-0.01, 0.01), 0.45, 0.8)));
          scene.SetPose(object, pose);
          scene.Commit();
          const RenderOutput output = renderer.Render(camera, Lighting{}, RenderOptions{});
          Frame frame;
          frame.image_id = frame_index;
          frame.intrinsics = camera;
          frame.rgb = SimulateRgb(sensor.rgb, output.rgb, DeriveSeed(options->seed, frame_index));
          frame.depth = SimulateDepth(sensor, output, camera, DeriveSeed(options->seed, frame_index));
          if (frame_index == 0) {
            cv::Mat mask(camera.height, camera.width, CV_8U, cv::Scalar(0));
            for (const ObjectRender& o : output.objects) mask = o.mask_visib.clone();
            refiner.InitializeAppearance(frame, mask);
            continue;
          }
          timings.Step(frame, previous, refiner, mask_renderer, ranker, pose);
        }
      setup = {{"image", "640x480"}, {"triangles", mesh.triangles.size()},
                 {"sensor", sensor.name()}, {"viewpoint_views", model->views().size()},
                 {"viewpoint_model_build_ms", build_ms}};
      }
      setup["frames"] = timings.refine_ms.size();
      setup["threads"] = 1;
      nlohmann::ordered_json report;
      report["setup"] = setup;
      report["median_ms"] = {{"refine", Median(timings.refine_ms)},
                             {"mask_render", Median(timings.mask_ms)},
                             {"rank", Median(timings.rank_ms)},
                             {"appearance_update", Median(timings.update_ms)}};
      nlohmann::ordered_json stage_json;
      for (const auto& [stage, values] : timings.stages) stage_json[stage] = Median(values);
      report["refine_stages_median_ms"] = stage_json;
      report["refine_median_iterations"] = Median(timings.iterations);
      report["refine_median_error"] = {{"translation_mm", Median(timings.translation_error_mm)},
                                       {"rotation_deg", Median(timings.rotation_error_deg)}};
      report["refine_converged_fraction"] =
          timings.refine_ms.empty() ? 0.0 : double(timings.converged) / timings.refine_ms.size();
      if (options->json) {
        std::cout << report.dump(2) << "\n";
      } else {
        std::printf("# rrbench bench refine\n\n%s\n\n", setup.dump().c_str());
        std::printf("| part | median ms |\n|---|---:|\n");
        for (const auto& [part, value] : report["median_ms"].items()) {
          std::printf("| %s | %.3f |\n", part.c_str(), value.get<double>());
        }
        for (const auto& [stage, value] : stage_json.items()) {
          std::printf("| refine: %s | %.3f |\n", stage.c_str(), value.get<double>());
        }
        std::printf("\nmedian iterations %.1f, converged %.0f%%, median error %.2f mm %.2f deg "
                    "(rotation not symmetry-aware)\n",
                    Median(timings.iterations), 100.0 * report["refine_converged_fraction"].get<double>(),
                    Median(timings.translation_error_mm), Median(timings.rotation_error_deg));
      }
      return 0;
    };
  });
}

}  // namespace rrbench::tools
