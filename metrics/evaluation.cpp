#include "metrics/evaluation.h"

#include <set>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "metrics/results_loading.h"
#include "metrics/runtime.h"
#include "metrics/scores_json.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

void EvalOptions::Check() const {
  if (bench_dir.empty()) throw InputError("", "--bench", "a benchmark folder");
  if (results_path.empty()) throw InputError("", "--results", "a results file or folder");
  if (out_dir.empty()) throw InputError("", "--out", "an output folder");
  errors.Check();
  model_points.Check();
  if (shard) shard->Check();
  if (merge && shard) throw InputError("", "--merge", "no --shard with --merge");
  scores.Check();
}

EvalOutput Evaluate(const EvalOptions& options) {
  options.Check();
  GroundTruthSources sources;
  sources.annotation_dir = options.annotation_dir;
  sources.targets_file = options.targets_file;
  const GroundTruth truth = LoadGroundTruth(options.bench_dir, sources);
  const MethodResults loaded = LoadResults(options.results_path, options.method);
  const std::string source = options.results_path.string();
  const MatchedResults matched = MatchResults(loaded.results, truth, source);

  const std::string signature =
      FrameErrorSignature(loaded.files, options.bench_dir, truth, options.errors, options.model_points,
                          options.annotation_dir, options.targets_file);
  EvalOutput output;
  output.frame_errors_path = FrameErrorCachePath(options.out_dir, signature);
  if (options.shard) {
    std::set<int> obj_ids;
    for (size_t index : ShardEpisodes(truth, *options.shard)) obj_ids.insert(truth.episodes[index].info.obj_id);
    const std::map<int, ObjectModel> models =
        LoadObjectModels(options.bench_dir / "models", obj_ids, options.model_points);
    output.shard = ComputeFrameErrorShard(truth, models, matched, options.errors, options.out_dir, signature,
                                          *options.shard);
    output.scored = false;
    return output;
  }
  const auto compute = [&] {
    std::set<int> obj_ids;
    for (const GtEpisode& episode : truth.episodes) obj_ids.insert(episode.info.obj_id);
    const std::map<int, ObjectModel> models =
        LoadObjectModels(options.bench_dir / "models", obj_ids, options.model_points);
    return ComputeFrameErrors(truth, models, matched, options.errors);
  };
  if (!options.use_cache && !options.merge) fs::remove(output.frame_errors_path);
  const std::vector<FrameErrorRecord> records =
      options.merge ? MergeFrameErrorParts(truth, options.out_dir, signature, output.frame_errors_path)
                    : CachedFrameErrors(output.frame_errors_path, signature, compute, &output.cache_hit);

  output.scores = ComputeScores(loaded.method, records, truth.families, truth.objects, truth.events, options.scores);
  const std::map<std::string, RuntimeGroup> runtime = ComputeRuntimeBreakdown(loaded.results);
  output.scores_json = ScoresToJson(output.scores, runtime);
  int missing = 0, evaluated = 0;
  for (const FrameErrorRecord& record : records) {
    if (record.visib_fract < options.scores.visib_threshold) continue;
    ++evaluated;
    if (!record.has_estimate) ++missing;
  }
  FunnelOptions funnel_options;
  funnel_options.window = options.scores.events.window;
  funnel_options.threshold_fraction = options.scores.threshold_fraction;
  const std::set<int> funnel_objects = FunnelObjects(truth, matched, funnel_options);
  const std::map<int, ObjectModel> funnel_models =
      funnel_objects.empty() ? std::map<int, ObjectModel>{}
                             : LoadObjectModels(options.bench_dir / "models", funnel_objects, options.model_points);
  output.funnel = ComputeRecoveryFunnel(truth, funnel_models, matched, funnel_options, source);
  output.scores_json["recovery_funnel"] = FunnelToJson(output.funnel, truth.families);
  int results_projected = 0;
  for (const FrameResult& result : loaded.results) results_projected += result.rotation_projected ? 1 : 0;
  output.scores_json["diagnostics"] = {{"results_read", loaded.results.size()},
                                       {"results_rotations_projected", results_projected},
                                       {"gt_rotations_projected", truth.rotations_projected},
                                       {"targets", options.targets_file.empty() ? nlohmann::ordered_json(nullptr)
                                                                                : nlohmann::ordered_json(options.targets_file.string())},
                                       {"episode_images_outside_targets", truth.images_outside_targets},
                                       {"results_matched", matched.by_frame.size()},
                                       {"results_outside_episodes", matched.unmatched},
                                       {"episode_images", records.size()},
                                       {"evaluated_frames", evaluated},
                                       {"evaluated_frames_without_estimate", missing}};
  output.scores_json["signature"] = signature;
  output.scores_json["frame_errors"] = output.frame_errors_path.filename().string();
  output.scores_json["scoring_context"] = "scoring_context.json";

  WriteScoringContext(truth, options.out_dir / "scoring_context.json");
  nlohmann::ordered_json config = {{"bench", options.bench_dir.string()},
                                   {"annotation", options.annotation_dir.empty() ? options.bench_dir.string()
                                                                                 : options.annotation_dir.string()},
                                   {"results", options.results_path.string()},
                                   {"out", options.out_dir.string()},
                                   {"method", loaded.method},
                                   {"point_threshold_fraction", options.errors.point_threshold_fraction},
                                   {"max_model_points", options.model_points.max_points},
                                   {"model_point_seed", options.model_points.seed},
                                   {"cache", options.use_cache}};
  config["scores"] = ScoreOptionsToJson(options.scores);
  WriteJsonFile(nlohmann::json(config), options.out_dir / "eval_config.json");
  output.scores_path = options.out_dir / "scores.json";
  WriteJsonFile(nlohmann::json(output.scores_json), output.scores_path);
  return output;
}

}  // namespace rrbench::metrics
