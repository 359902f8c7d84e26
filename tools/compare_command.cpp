// rrbench compare: a Markdown diff of two scores.json, exit 1 beyond tolerance (for CI).
#include <iostream>
#include <memory>

#include "dataset/core/atomic_file.h"
#include "metrics/compare.h"
#include "tools/command.h"

namespace rrbench::tools {

void AddCompareCommand(CLI::App& app, Action& run) {
  struct Options {
    std::string baseline, current, out;
    metrics::CompareOptions compare;
    bool all = false;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "compare", "Compare the scores of two scores.json files; exit 1 when one differs beyond the tolerance");
  command->add_option("BASELINE", options->baseline, "baseline scores.json")->required();
  command->add_option("CURRENT", options->current, "current scores.json")->required();
  command->add_option("--tolerance", options->compare.tolerance,
                      "largest accepted absolute change of a score (percentage points, frames, counts)")
      ->capture_default_str();
  CLI::Option* timing = command->add_flag("--timing", options->compare.timing,
                    "also compare timing (FPS, runtime ms), which is left out by default: it varies between runs");
  command->add_option("--timing-tolerance", options->compare.timing_tolerance,
                      "with --timing: largest accepted relative change of a timing (0.5 = 50 %), plus --tolerance")
      ->capture_default_str()
      ->needs(timing);  // not silently ignored without --timing
  command->add_flag("--regressions-only", options->compare.regressions_only,
                    "fail only on changes for the worse (higher is better, except delays, missing, failure rates, ms)");
  command->add_flag("--all", options->all,
                    "list every score, not only those beyond tolerance, and the timing left out");
  command->add_option("--out", options->out, "also write the Markdown (or JSON with --json) to this file");
  command->add_flag("--json", options->json, "print JSON instead of Markdown");
  command->footer(
      "Timing (fps, and keys or objects ending in _fps, _hz, _ms, _s: runtime's milliseconds) is left out\n"
      "of the verdict unless --timing; then a timing is beyond when it changes by more than\n"
      "--timing-tolerance x |baseline| + --tolerance. Rows of event groups (events.*, recovery_funnel.*)\n"
      "show how many events the group holds.\n"
      "Exit codes: 0 all within tolerance, 1 some score beyond it, 2 bad input.\n"
      "Examples:\n"
      "  rrbench compare ci/baseline/scores.json out/eval/scores.json --tolerance 0.5\n"
      "  rrbench compare old.json new.json --regressions-only --all --out diff.md\n"
      "  rrbench compare old.json new.json --timing --timing-tolerance 0.3   # also fail on a 30 % slowdown");
  command->callback([&run, options] {
    run = [options] {
      options->compare.Check();
      const metrics::Comparison comparison =
          metrics::CompareScores(metrics::ReadScoresForComparison(options->baseline),
                                 metrics::ReadScoresForComparison(options->current), options->compare);
      const std::string text = options->json
                                   ? metrics::ComparisonToJson(comparison, options->compare).dump(2) + "\n"
                                   : metrics::ComparisonToMarkdown(comparison, options->compare, options->all);
      std::cout << text;
      if (!options->out.empty()) WriteFileAtomically(options->out, text);
      return comparison.beyond > 0 ? 1 : 0;
    };
  });
}

}  // namespace rrbench::tools
