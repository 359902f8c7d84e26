// rrbench run: generate (or reuse) a preset, track it with every tracker, evaluate, report.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "dataset/core/atomic_file.h"
#include "dataset/generator/benchmark_generator.h"
#include "dataset/bop/benchmark_info.h"
#include "dataset/core/json_io.h"
#include "dataset/bop/motion_profile.h"
#include "metrics/evaluation.h"
#include "metrics/report.h"
#include "metrics/tables.h"
#include "tools/command.h"
#include "tools/progress_bar.h"
#include "tools/track_runner.h"
#include "tracker/factory/tracker_factory.h"

namespace rrbench::tools {

void AddRunCommand(CLI::App& app, Action& run) {
  struct Options {
    std::string preset = "mini";
    std::string out;
    int jobs = 2;
    std::string config;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "run", "Generate (or reuse) a benchmark, track it with every tracker, evaluate and print Table II");
  command->add_option("--preset", options->preset, "mini, full, or a preset file (scenes/*.json)")->capture_default_str();
  command->add_option("--out", options->out, "output folder: bench/, track/<tracker>/, eval/<tracker>/, report/, report.md")
      ->required();
  command->add_option("--jobs", options->jobs, "videos generated and episodes tracked at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  command->add_option("--config", options->config,
                      "JSON file {\"<tracker type>\": {options}, ...} of tracker options (default: defaults)");
  command->footer(
      "Example:\n"
      "  rrbench run --preset mini --out out/run_mini\n"
      "Rerunning resumes generation and reuses cached frame errors; tracking is redone.");
  command->callback([&run, options] {
    run = [options] {
      const std::filesystem::path out = options->out;
      const std::filesystem::path bench = out / "bench";
      {
        const Preset preset = ReadPreset(ResolvePresetPath(options->preset));
        GenerateOptions generate;
        generate.jobs = options->jobs;
        ProgressBar bar("generate");
        generate.progress = [&bar](const GenerateProgress& progress) {
          bar.Update(progress.frames_done, progress.frames_total,
                     std::to_string(progress.videos_done) + "/" + std::to_string(progress.videos_total) + " videos");
        };
        GenerateBenchmark(preset, bench, generate);
        bar.Finish();
      }
      nlohmann::json configs = nlohmann::json::object();
      if (!options->config.empty()) {
        configs = ReadJsonFile(options->config);
        const JsonReader reader(configs, options->config);
        reader.ExpectObject();
        reader.RejectUnknownKeys(TrackerFactory::KnownTypes());
      }
      metrics::ReportOptions report;
      for (const std::string& tracker : TrackerFactory::KnownTypes()) {
        TrackOptions track;
        track.bench = bench.string();
        track.tracker = tracker;
        track.out = (out / "track" / tracker).string();
        track.cache = (out / "viewpoint_models").string();
        track.jobs = options->jobs;
        if (configs.contains(tracker)) {
          nlohmann::json config = configs.at(tracker);
          config["type"] = tracker;
          track.config = (out / ("config_" + tracker + ".json")).string();
          WriteJsonFile(config, track.config);
        }
        const TrackSummary summary = TrackBenchmark(track);
        metrics::EvalOptions eval;
        eval.bench_dir = bench;
        eval.results_path = summary.results_path;
        eval.out_dir = out / "eval" / tracker;
        eval.method = tracker;
        report.scores_files.push_back(metrics::Evaluate(eval).scores_path);
      }
      report.out_dir = out / "report";
      const metrics::ReportOutput output = metrics::WriteReport(report);
      std::ostringstream markdown;
      markdown << "# rrbench run --preset " << options->preset << "\n\n"
               << "Benchmark: `" << bench.string() << "` (`rrbench info " << bench.string() << "` prints its Table I).\n\n"
               << "## Table II\n\n" << metrics::ToMarkdown(output.accuracy) << "\n"
               << "## Recovery (Table IV)\n\n" << metrics::ToMarkdown(output.recovery) << "\n"
               << "## State honesty\n\n" << metrics::ToMarkdown(output.state_honesty) << "\n"
               << "## Motion profile\n\n"
               << MotionProfilesToMarkdown(BenchmarkMotionProfiles(bench, ReadBenchmarkInfo(bench))) << "\n"
               << "## Files\n\n";
      for (const std::filesystem::path& file : output.written) {
        const std::string relative = std::filesystem::relative(file, out).string();
        if (file.extension() == ".png" || file.extension() == ".svg") {
          markdown << "![" << relative << "](" << relative << ")\n\n";
        } else {
          markdown << "- [" << relative << "](" << relative << ")\n";
        }
      }
      WriteFileAtomically(out / "report.md", markdown.str());
      std::cout << metrics::ToMarkdown(output.accuracy) << '\n'
                << "report written to " << (out / "report.md").string() << '\n';
      return 0;
    };
  });
}

}  // namespace rrbench::tools
