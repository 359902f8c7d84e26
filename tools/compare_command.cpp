// rrbench compare: a Markdown diff of two scores.json, exit 1 beyond tolerance (for CI).
#include <iostream>
#include <memory>

#include "dataset/core/atomic_file.h"
#include "dataset/core/json_io.h"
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
      "compare", "Compare every score of two scores.json files; exit 1 when one differs beyond the tolerance");
  command->add_option("BASELINE", options->baseline, "baseline scores.json")->required();
  command->add_option("CURRENT", options->current, "current scores.json")->required();
  command->add_option("--tolerance", options->compare.tolerance,
                      "largest accepted absolute change (percentage points, Hz, frames)")
      ->capture_default_str();
  command->add_flag("--regressions-only", options->compare.regressions_only,
                    "fail only on changes for the worse (higher is better, except delay and missing)");
  command->add_flag("--all", options->all, "list every score, not only those beyond tolerance");
  command->add_option("--out", options->out, "also write the Markdown (or JSON with --json) to this file");
  command->add_flag("--json", options->json, "print JSON instead of Markdown");
  command->footer(
      "Exit codes: 0 all within tolerance, 1 some score beyond it, 2 bad input.\n"
      "Examples:\n"
      "  rrbench compare ci/baseline/scores.json out/eval/scores.json --tolerance 0.5\n"
      "  rrbench compare old.json new.json --regressions-only --all --out diff.md");
  command->callback([&run, options] {
    run = [options] {
      const metrics::Comparison comparison = metrics::CompareScores(
          ReadJsonFile(options->baseline), ReadJsonFile(options->current), options->compare);
      std::string text;
      if (options->json) {
        nlohmann::ordered_json rows = nlohmann::ordered_json::array();
        for (const metrics::ScoreDifference& d : comparison.scores) {
          rows.push_back({{"score", d.key},
                          {"baseline", d.baseline ? nlohmann::ordered_json(*d.baseline) : nlohmann::ordered_json(nullptr)},
                          {"current", d.current ? nlohmann::ordered_json(*d.current) : nlohmann::ordered_json(nullptr)},
                          {"beyond", d.beyond}});
        }
        text = nlohmann::ordered_json{{"tolerance", options->compare.tolerance},
                                      {"regressions_only", options->compare.regressions_only},
                                      {"beyond", comparison.beyond},
                                      {"scores", rows}}
                   .dump(2) + "\n";
      } else {
        text = metrics::ComparisonToMarkdown(comparison, options->compare, options->all);
      }
      std::cout << text;
      if (!options->out.empty()) WriteFileAtomically(options->out, text);
      return comparison.beyond > 0 ? 1 : 0;
    };
  });
}

}  // namespace rrbench::tools
