// rrbench diagnose: where a tracker's failures come from, stage by stage, measured against the
// ground truth of a generated benchmark (the tracker itself never sees it).
#include <iostream>
#include <memory>

#include "dataset/core/json_io.h"
#include "tools/command.h"
#include "tools/progress_bar.h"
#include "tools/refiner_basin.h"

namespace rrbench::tools {
namespace {

void AddDiagnoseRefinerSubcommand(CLI::App& diagnose, Action& run) {
  struct Options {
    std::string bench;
    std::string config;
    std::string cache;
    bool json = false;
    RefinerBasinOptions study;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = diagnose.add_subcommand(
      "refiner", "Refiner basin and precision per family and visibility: refined from the truth, the previous "
                 "frame's truth, its constant-velocity extrapolation and growing perturbations");
  command->add_option("--bench", options->bench, "benchmark folder (e.g. the dev preset)")->required();
  command->add_option("--stride", options->study.stride, "sample every k-th frame of an episode")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--samples-per-episode", options->study.max_samples_per_episode,
                      "at most this many sampled frames per episode")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--seed", options->study.seed, "perturbation directions")->capture_default_str();
  command->add_option("--config", options->config,
                      "JSON file with the tracker's \"refiner\" and \"viewpoint_model\" options (and \"type\")");
  command->add_option("--cache", options->cache, "viewpoint-model cache folder (default: built in memory)");
  command->add_flag("--json", options->json, "print JSON instead of Markdown");
  command->footer(
      "Separates \"the refiner cannot hold the object even from the truth\" from \"the loop hands it a bad\n"
      "start\". On frames with visib_fract >= 0.1, the colour model is the one a perfect tracker holds\n"
      "(first frame, then updated at the previous frame's truth). A pose is correct below 0.1 d ADD-S.\n"
      "One thread. Example: rrbench diagnose refiner --bench out/dev --stride 10");
  command->callback([&run, options] {
    run = [options] {
      if (!options->config.empty()) options->study.config = ReadJsonFile(options->config);
      options->study.cache = options->cache;
      ProgressBar bar("diagnose refiner");
      const RefinerBasinReport report = RunRefinerBasin(
          options->bench, options->study, [&bar](int done, int total) { bar.Update(done, total, "episodes"); });
      bar.Finish();
      if (options->json) {
        std::cout << report.ToJson().dump(2) << "\n";
      } else {
        std::cout << report.ToMarkdown();
      }
      return 0;
    };
  });
}

}  // namespace

void AddDiagnoseCommand(CLI::App& app, Action& run) {
  CLI::App* diagnose = app.add_subcommand(
      "diagnose", "Attribute a tracker's failures to a stage, against a benchmark's ground truth");
  diagnose->require_subcommand(1);
  AddDiagnoseRefinerSubcommand(*diagnose, run);
}

}  // namespace rrbench::tools
