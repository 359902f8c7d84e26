#include "metrics/rescoring.h"

#include "dataset/core/json_io.h"
#include "metrics/scores_json.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

LoadedEvaluation LoadEvaluation(const fs::path& scores_path, const ScoreOptions* options) {
  const nlohmann::json document = ReadJsonFile(scores_path);
  const std::string file = scores_path.string();
  const JsonReader root(document, file);
  const fs::path dir = scores_path.parent_path();
  LoadedEvaluation loaded;
  loaded.records = ReadFrameErrorsCsv(dir / root["frame_errors"].String());
  loaded.context = ReadScoringContext(dir / root["scoring_context"].String());
  const ScoreOptions recorded = ScoreOptionsFromJson(document["options"], file);
  loaded.runtime = RuntimeFromJson(document["runtime"], file);
  if (root.Has("recovery_funnel")) loaded.funnel = FunnelCountsFromJson(document["recovery_funnel"], file);
  loaded.scores = ComputeScores(root["method"].String(), loaded.records, loaded.context.families,
                                loaded.context.objects, loaded.context.events, options ? *options : recorded);
  return loaded;
}

}  // namespace rrbench::metrics
