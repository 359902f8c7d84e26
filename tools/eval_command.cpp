// rrbench eval: per-frame errors and every score of one method's results on a benchmark.
#include <cmath>
#include <iostream>
#include <memory>

#include "dataset/bop/bop_targets.h"
#include "dataset/core/atomic_file.h"
#include "dataset/core/shard.h"
#include "metrics/evaluation.h"
#include "metrics/tables.h"
#include "tools/benchmark_source.h"
#include "tools/command.h"

namespace rrbench::tools {
namespace {

// The YCB-Video toolbox's AUC (VOCap up to an absolute 0.1 m), which papers on YCB-Video report
// as "ADD-S AUC": its own lines, so it is never mistaken for the 0.1 d AUC of the tables.
std::string YcbvLines(const metrics::MethodScores& scores) {
  char line[256];
  std::string text = "YCB-Video toolbox AUC (VOCap, absolute 0.1 m, not 0.1 d):\n";
  std::snprintf(line, sizeof(line), "  MEAN: ADD-S %.1f, ADD %.1f\n", scores.mean.adds_auc_ycbv, scores.mean.add_auc_ycbv);
  text += line;
  for (const auto& [obj_id, object] : scores.objects) {
    const auto name = scores.object_names.find(obj_id);
    std::snprintf(line, sizeof(line), "  obj %d (%s): ADD-S %.1f, ADD %.1f\n", obj_id,
                  name == scores.object_names.end() ? "" : name->second.c_str(), object.adds_auc_ycbv,
                  object.add_auc_ycbv);
    text += line;
  }
  return text;
}

}  // namespace

void AddEvalCommand(CLI::App& app, Action& run) {
  struct Options {
    metrics::EvalOptions eval;
    std::string bench, results, out, auc = "exact", targets = "auto";
    bool no_cache = false;
    bool json = false;
    std::string shard;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "eval", "Evaluate one method's results: ADD/ADD-S AUC and AR per object, family and MEAN, FPS, recovery events");
  command->add_option("--bench", options->bench,
                      "benchmark folder (benchmark.json, families, models/), or a plain BOP dataset or split "
                      "folder (its episodes derived into OUT/derived, as rrbench track derives them)")
      ->required();
  command->add_option("--results", options->results,
                      "our per-frame JSONL, a BOP results CSV, a folder holding one, or a folder of "
                      "<scene_id>_<obj_id>/ob_in_cam/<im_id>.txt (FoundationPose)")
      ->required();
  command->add_option("--out", options->out, "output folder (scores.json, frame errors, config)")->required();
  command->add_option("--targets", options->targets,
                      "BOP target list restricting the evaluated images: a test_targets_bop19.json, 'auto' (the "
                      "one beside the split folders, when there is one) or 'none'")
      ->capture_default_str();
  command->add_option("--method", options->eval.method, "name in tables (default: from the results' file name)");
  command->add_option("--visib-threshold", options->eval.scores.visib_threshold,
                      "evaluated frames: visib_fract >= this")
      ->capture_default_str();
  command->add_option("--threshold", options->eval.scores.threshold_fraction,
                      "AUC limit and AR threshold as a share of the diameter")
      ->capture_default_str();
  command->add_option("--absolute-threshold", options->eval.scores.absolute_threshold,
                      "YCB-Video AUC limit in metres")
      ->capture_default_str();
  command->add_option("--auc", options->auc, "AUC: exact | vocap | trapezoid101")->capture_default_str();
  command->add_option("--point-threshold", options->eval.errors.point_threshold_fraction,
                      "point-level AR threshold as a share of the diameter (events)")
      ->capture_default_str();
  command->add_option("--event-window", options->eval.scores.events.window, "frames after reappearance searched")
      ->capture_default_str();
  command->add_option("--event-post-window", options->eval.scores.events.post_window,
                      "frames averaged from the first success")
      ->capture_default_str();
  command->add_option("--event-success", options->eval.scores.events.success_point_recall,
                      "success: ADD-S point-level AR >= this")
      ->capture_default_str();
  command->add_option("--max-model-points", options->eval.model_points.max_points,
                      "model points: the mesh vertices, or a seeded subset of this many")
      ->capture_default_str();
  command->add_flag("--no-cache", options->no_cache, "recompute the frame errors even when cached");
  command->add_flag("--json", options->json, "print scores.json instead of the Markdown summary");
  command->add_option("--shard", options->shard,
                      "K/N: only the error stage of shard K (0-based) of N, a partition of the episodes by "
                      "frame count, into OUT/frame_errors.<signature>.parts/; a rerun resumes (docs/cluster.md)");
  command->add_flag("--merge", options->eval.merge,
                    "join the shards' error parts (same options), then score: no error computed, "
                    "fail naming missing episodes")
      ->excludes("--shard");
  command->footer(
      "Writes OUT/scores.json, OUT/frame_errors.<signature>.csv (reused while the inputs and error\n"
      "options are unchanged), OUT/scoring_context.json and OUT/eval_config.json; for a plain BOP\n"
      "split also OUT/derived (episodes, events, visibility: docs/real_data.md).\n"
      "Examples:\n"
      "  rrbench eval --bench out/mini --results out/track/rrtrack/results.jsonl --out out/eval/rrtrack\n"
      "  rrbench eval --bench out/mini --results fp_debug/ --method FoundationPose --out out/eval/fp\n"
      "  rrbench eval --bench out/mini --results gigapose_mini-test.csv --auc vocap --out out/eval/gp --json\n"
      "  rrbench eval --bench out/mini --results out/r --out out/eval/r --shard 0/2   # and 1/2\n"
      "  rrbench eval --bench out/mini --results out/r --out out/eval/r --merge");
  command->callback([&run, options] {
    run = [options] {
      metrics::EvalOptions eval = options->eval;
      eval.results_path = options->results;
      eval.out_dir = options->out;
      EnsureWritableFolder(eval.out_dir);
      const BenchmarkSource source = OpenDerivingBenchmark(options->bench, eval.out_dir / "derived");
      eval.bench_dir = source.data_dir;
      if (source.derived) eval.annotation_dir = source.annotation_dir;
      if (options->targets == "auto") {
        eval.targets_file = FindBopTargetsFile(source.data_dir);
      } else if (options->targets != "none") {
        eval.targets_file = options->targets;
      }
      if (!eval.targets_file.empty()) {
        std::cerr << "rrbench: evaluating only the images of the target list " << eval.targets_file.string() << "\n";
      }
      eval.scores.auc_method = metrics::ParseAucMethod(options->auc, "--auc");
      eval.use_cache = !options->no_cache;
      if (!options->shard.empty()) eval.shard = ParseShard(options->shard);
      const metrics::EvalOutput output = metrics::Evaluate(eval);
      if (!output.scored) {
        std::cerr << "rrbench: shard " << eval.shard->ToString() << ": frame errors of " << output.shard.episodes
                  << " episodes (" << output.shard.computed << " computed, the others complete) in "
                  << output.shard.parts_dir.string() << "; after every shard: rrbench eval ... --merge\n";
        return 0;
      }
      if (options->json) {
        std::cout << output.scores_json.dump(2) << '\n';
        return 0;
      }
      std::cout << metrics::ToMarkdown(metrics::AccuracyTable({output.scores})) << '\n'
                << metrics::ToMarkdown(metrics::RecoveryTable({output.scores})) << '\n'
                << metrics::ToMarkdown(metrics::StateHonestyTable({output.scores})) << '\n'
                << metrics::ToMarkdown(metrics::RecoveryFunnelTable(output.scores.method, output.funnel,
                                                                    output.scores.families))
                << '\n'
                << YcbvLines(output.scores)
                << "rotations projected onto the nearest rotation: "
                << output.scores_json["diagnostics"]["results_rotations_projected"].get<int>() << " of the results, "
                << output.scores_json["diagnostics"]["gt_rotations_projected"].get<int>() << " of the ground truth\n"
                << "frame errors " << (output.cache_hit ? "reused from " : "written to ")
                << output.frame_errors_path.string() << "\nscores written to " << output.scores_path.string()
                << '\n';
      return 0;
    };
  });
}

}  // namespace rrbench::tools
