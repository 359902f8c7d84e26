#pragma once

#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "dataset/core/shard.h"
#include "metrics/aggregation.h"
#include "metrics/error_parts.h"
#include "metrics/error_cache.h"
#include "metrics/object_models.h"
#include "metrics/recovery_funnel.h"
#include "metrics/runtime.h"

namespace rrbench::metrics {

/// What `rrbench eval` does, as options.
struct EvalOptions {
  std::filesystem::path bench_dir;     ///< benchmark folder (benchmark.json, families, models/)
  std::filesystem::path results_path;  ///< a results file or folder (LoadResults)
  std::filesystem::path out_dir;       ///< where scores.json and the frame errors go
  std::string method;                  ///< name in tables; "" = from the results' file name
  ErrorOptions errors;
  ModelPointOptions model_points;
  ScoreOptions scores;
  bool use_cache = true;               ///< reuse frame errors cached under the same signature
  /// Only the error stage of this shard's episodes (ComputeFrameErrorShard): writes their parts,
  /// scores nothing. 0/1 is a shard too (every episode's part), so an array of one job works.
  std::optional<Shard> shard;
  /// Join the shards' error parts (MergeFrameErrorParts) instead of computing errors, then score.
  bool merge = false;
  /// The annotation (benchmark.json, episodes.json, scene_gt_info.json) when it is not in
  /// bench_dir: a plain BOP dataset's derived annotation; "" = bench_dir.
  std::filesystem::path annotation_dir = {};
  /// A BOP target list restricting the evaluated images (GroundTruthSources); "" = none.
  std::filesystem::path targets_file = {};
  void Check() const;                  ///< throws InputError for a bad option
};

/// What an evaluation wrote.
struct EvalOutput {
  MethodScores scores;
  nlohmann::ordered_json scores_json;     ///< the content of scores.json
  std::filesystem::path scores_path;      ///< out_dir/scores.json
  std::filesystem::path frame_errors_path;
  bool cache_hit = false;
  RecoveryFunnel funnel;  ///< from the results' signals.recovery (all zero without)
  bool scored = true;        ///< false for a shard: only `shard` is set
  ErrorShardReport shard;    ///< what a shard computed
};

/// Loads the ground truth and the results, matches them (MatchResults' rules), computes or
/// reuses the per-frame errors, scores them, and writes atomically into out_dir:
/// scores.json, frame_errors.<signature>.csv, scoring_context.json and eval_config.json (the
/// resolved options). scores.json names the other files, so `rrbench report` can rebuild
/// every table from it without the benchmark. With a shard, only that shard's error parts are
/// written; with `merge`, the parts are joined and scored, and every file written is byte for
/// byte what one unsharded evaluation writes.
EvalOutput Evaluate(const EvalOptions& options);

}  // namespace rrbench::metrics
