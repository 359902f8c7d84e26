// score_benchmark BENCH OUT: runs the depth_centroid tracker over every episode of an rrbench
// benchmark through the rrbench libraries (no rrbench program involved) and scores it as
// `rrbench eval` does. The tracker is registered at link time and made by rrbench's factory by
// name, as `rrbench track --tracker depth_centroid` makes it from the plugin.
#include <cstdio>
#include <iostream>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/bop/results_io.h"
#include "dataset/core/input_error.h"
#include "dataset/core/mesh_io.h"
#include "metrics/evaluation.h"
#include "metrics/tables.h"
#include "register_tracker.h"
#include "tracker/factory/tracker_factory.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: score_benchmark BENCH OUT\n";
    return 2;
  }
  const fs::path bench = argv[1], out = argv[2];
  try {
    rrbench::TrackerRegistry::Global().Add(custom::DepthCentroidType(), "score_benchmark");
    const rrbench::TrackerFactory factory({{"type", "depth_centroid"}}, "score_benchmark");
    const std::map<int, rrbench::ModelInfo> model_infos = rrbench::ReadModelsInfo(bench / "models");
    std::vector<rrbench::FrameResult> results;
    for (const rrbench::FamilyInfo& family : rrbench::ReadBenchmarkInfo(bench).families) {
      for (int scene_id : family.scene_ids) {
        char folder[16];
        std::snprintf(folder, sizeof(folder), "%06d", scene_id);
        const fs::path scene_dir = bench / family.name / folder;
        const rrbench::BopScene scene = rrbench::ReadBopScene(scene_dir);
        for (const rrbench::EpisodeInfo& episode : rrbench::ReadSceneEpisodes(scene_dir).episodes) {
          rrbench::ObjectModel object;
          rrbench::MeshLoadOptions load;
          load.scale_to_metres = 0.001;  // BOP models are in millimetres
          object.mesh = rrbench::LoadMesh(rrbench::ModelPath(bench / "models", episode.obj_id), load);
          object.info = model_infos.at(episode.obj_id);
          // The tracker gets the first frame's ground truth only.
          rrbench::TrackerInit init;
          init.frame = rrbench::ReadFrame(scene_dir, scene, episode.first_image);
          init.cam_from_obj = scene.gt.at(episode.first_image).at(episode.gt_index).cam_from_obj;
          init.visible_mask = rrbench::ReadMask(scene_dir, episode.first_image, episode.gt_index, true);
          const std::unique_ptr<rrbench::Tracker> tracker = factory.Make(object, init);
          for (int image_id = episode.first_image; image_id <= episode.last_image; ++image_id) {
            rrbench::FrameResult result;
            result.scene_id = scene_id;
            result.im_id = image_id;
            result.obj_id = episode.obj_id;
            result.episode_id = episode.episode_id;
            if (image_id == episode.first_image) {
              result.cam_from_obj = init.cam_from_obj;
              result.state = "initialised";
              result.score = 1.0;
            } else {
              rrbench::TrackResult tracked = tracker->Track(rrbench::ReadFrame(scene_dir, scene, image_id));
              result.cam_from_obj = tracked.cam_from_obj;
              result.state = rrbench::TrackStateName(tracked.state);
              result.score = tracked.score;
            }
            results.push_back(result);
          }
        }
      }
    }
    rrbench::WriteResultsJsonl(results, out / "depth_centroid.jsonl");
    rrbench::metrics::EvalOptions eval;
    eval.bench_dir = bench;
    eval.results_path = out / "depth_centroid.jsonl";
    eval.out_dir = out / "eval";
    const rrbench::metrics::EvalOutput scored = rrbench::metrics::Evaluate(eval);
    std::cout << "tracked " << results.size() << " frames with " << factory.type() << "\n"
              << rrbench::metrics::ToMarkdown(rrbench::metrics::AccuracyTable({scored.scores}));
    return 0;
  } catch (const rrbench::InputError& error) {
    std::cerr << "score_benchmark: " << error.what() << "\n";
    return 2;
  }
}
