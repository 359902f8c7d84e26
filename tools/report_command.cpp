// rrbench report: rebuilds the tables and plots from one or more scores.json.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "dataset/core/atomic_file.h"
#include "metrics/report.h"
#include "tools/command.h"

namespace rrbench::tools {

void AddReportCommand(CLI::App& app, Action& run) {
  struct Options {
    std::vector<std::string> scores;
    std::string out;
    std::string formats = "md,tex,csv,json";
    std::string auc;
    double visib_threshold = -1.0;
    double threshold_fraction = -1.0;
    bool no_plots = false;
    bool all_timelines = false;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "report", "Rebuild the paper's tables (II, III, IV, runtime) and plots from scores.json files, without recomputing errors");
  command->add_option("SCORES", options->scores, "scores.json of each method, in table order")->required();
  command->add_option("--out", options->out, "output folder")->required();
  command->add_option("--format", options->formats, "table formats, comma-separated: md, tex, csv, json")
      ->capture_default_str();
  command->add_option("--auc", options->auc, "rescore with AUC exact | vocap | trapezoid101 (default: as recorded)");
  command->add_option("--visib-threshold", options->visib_threshold,
                      "rescore with evaluated frames at visib_fract >= this (default: as recorded)");
  command->add_option("--threshold", options->threshold_fraction,
                      "rescore with AUC limit and AR threshold at this share of the diameter (default: as recorded)");
  command->add_flag("--no-plots", options->no_plots, "tables only");
  command->add_flag("--all-timelines", options->all_timelines, "a timeline for every episode, not only those with events");
  command->add_flag("--json", options->json, "print the MEAN scores as JSON instead of Table II in Markdown");
  command->footer(
      "Examples:\n"
      "  rrbench report out/eval/fp/scores.json out/eval/rrtrack/scores.json --out out/report\n"
      "  rrbench report out/eval/*/scores.json --out out/report_vocap --auc vocap --format md,tex");
  command->callback([&run, options] {
    run = [options] {
      metrics::ReportOptions report;
      for (const std::string& file : options->scores) report.scores_files.emplace_back(file);
      report.out_dir = options->out;
      EnsureWritableFolder(report.out_dir);
      report.formats.clear();
      std::stringstream formats(options->formats);
      for (std::string format; std::getline(formats, format, ',');) report.formats.insert(format);
      report.plots = !options->no_plots;
      report.all_timelines = options->all_timelines;
      if (!options->auc.empty() || options->visib_threshold >= 0.0 || options->threshold_fraction >= 0.0) {
        // Start from the first file's recorded options and change only what was given.
        metrics::ScoreOptions scores = metrics::LoadEvaluation(report.scores_files.front()).scores.options;
        if (!options->auc.empty()) scores.auc_method = metrics::ParseAucMethod(options->auc, "--auc");
        if (options->visib_threshold >= 0.0) scores.visib_threshold = options->visib_threshold;
        if (options->threshold_fraction >= 0.0) scores.threshold_fraction = options->threshold_fraction;
        report.scores = scores;
      }
      const metrics::ReportOutput output = metrics::WriteReport(report);
      if (options->json) {
        nlohmann::ordered_json methods = nlohmann::ordered_json::array();
        for (const metrics::MethodScores& m : output.methods) {
          methods.push_back({{"method", m.method},
                             {"add_auc", m.mean.add_auc},
                             {"add_ar", m.mean.add_ar},
                             {"adds_auc", m.mean.adds_auc},
                             {"adds_ar", m.mean.adds_ar},
                             {"fps", std::isfinite(m.mean_fps) ? nlohmann::ordered_json(m.mean_fps) : nlohmann::ordered_json(nullptr)},
                             {"success_rate", m.events.success_rate}});
        }
        std::cout << nlohmann::ordered_json{{"methods", methods}, {"files", output.written.size()}}.dump(2) << '\n';
      } else {
        std::cout << metrics::ToMarkdown(output.accuracy) << '\n'
                  << metrics::ToMarkdown(output.recovery) << '\n';
        for (const auto& [method, table] : output.funnel) std::cout << metrics::ToMarkdown(table) << '\n';
        std::cout << output.written.size() << " files written to " << options->out << '\n';
      }
      return 0;
    };
  });
}

}  // namespace rrbench::tools
