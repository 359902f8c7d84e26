#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "metrics/aggregation.h"
#include "metrics/recovery_funnel.h"
#include "metrics/runtime.h"

namespace rrbench::metrics {

/// The scores, records and runtime of one scores.json, rescored with `options` (when given) from
/// its cached frame errors and scoring context: what `rrbench report` rebuilds tables from.
struct LoadedEvaluation {
  MethodScores scores;
  std::vector<FrameErrorRecord> records;
  GroundTruth context;
  std::map<std::string, RuntimeGroup> runtime;
  /// The recovery funnel as eval recorded it (counts only); absent in files without one.
  std::optional<RecoveryFunnel> funnel;
};
LoadedEvaluation LoadEvaluation(const std::filesystem::path& scores_path, const ScoreOptions* options = nullptr);

}  // namespace rrbench::metrics
