// rrbench bench track: per-frame and per-module milliseconds of a whole tracker, by state.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/bop/results_io.h"
#include "dataset/core/statistics.h"
#include "tools/command.h"
#include "tools/track_runner.h"

namespace rrbench::tools {
namespace {

/// Empty lists report 0 ("not measured").
double Median(const std::vector<double>& values) { return rrbench::Median(values, 0.0); }

double Mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / values.size();
}

/// A scratch folder for the results, removed when it goes out of scope.
class ScratchFolder {
 public:
  ScratchFolder() {
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() / ("rrbench-bench-track-" + std::to_string(stamp));
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code error;
    std::filesystem::remove_all(path_, error);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// Frame and module times of one group of frames (a state, or all).
struct Group {
  std::vector<double> frame_ms;
  std::map<std::string, std::vector<double>> module_ms;

  void Add(const FrameResult& result) {
    frame_ms.push_back(1e3 * result.time_s);
    for (const auto& [module, ms] : result.module_ms) module_ms[module].push_back(ms);
  }
  nlohmann::ordered_json ToJson() const {
    nlohmann::ordered_json json = {{"frames", frame_ms.size()},
                                   {"median_ms", Median(frame_ms)},
                                   {"mean_ms", Mean(frame_ms)}};
    nlohmann::ordered_json modules = nlohmann::ordered_json::object();
    for (const auto& [module, ms] : module_ms) {
      modules[module] = {{"frames", ms.size()}, {"median_ms", Median(ms)}, {"mean_ms", Mean(ms)}};
    }
    json["modules"] = modules;
    return json;
  }
};

}  // namespace

void AddBenchTrackSubcommand(CLI::App& bench, Action& run) {
  struct Options {
    std::string bench;
    std::string tracker = "rrtrack";
    std::string config;
    std::string cache;
    int jobs = 1;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = bench.add_subcommand(
      "track", "Milliseconds per frame of a whole tracker on a benchmark, per state and module");
  command->add_option("--bench", options->bench, "benchmark folder (e.g. the mini preset)")->required();
  command->add_option("--tracker", options->tracker, "tracker type")->capture_default_str();
  command->add_option("--config", options->config, "JSON file of tracker options");
  command->add_option("--cache", options->cache, "viewpoint-model cache folder (default: a scratch folder)");
  command->add_option("--jobs", options->jobs, "episodes at once (1 keeps the timing clean)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  command->add_flag("--json", options->json, "print JSON instead of Markdown");
  command->footer(
      "Tracks every episode (each tracker on one thread) into a scratch folder that is removed\n"
      "afterwards, and reports the median and mean wall time per frame, overall and per tracker\n"
      "state (tracking, correcting, lost, recovering), with each module's time. The first frame\n"
      "of an episode (initialisation) is not counted.\n"
      "Example: rrbench bench track --bench out/mini/bench --tracker rrtrack");
  command->callback([&run, options] {
    run = [options] {
      const ScratchFolder scratch;
      TrackOptions track;
      track.bench = options->bench;
      track.tracker = options->tracker;
      track.config = options->config;
      track.out = (scratch.path() / "results").string();
      track.cache = options->cache.empty() ? (scratch.path() / "cache").string() : options->cache;
      track.jobs = options->jobs;
      const TrackSummary summary = TrackBenchmark(track);

      Group all;
      std::map<std::string, Group> states;
      for (const FrameResult& result : ReadResultsJsonl(summary.results_path)) {
        if (result.state == "initialised" || result.time_s < 0.0) continue;
        all.Add(result);
        states[result.state].Add(result);
      }
      nlohmann::ordered_json report = {{"bench", options->bench},
                                       {"tracker", options->tracker},
                                       {"episodes", summary.episodes},
                                       {"jobs", options->jobs},
                                       {"fps", all.frame_ms.empty() ? 0.0 : 1e3 / Mean(all.frame_ms)},
                                       {"all", all.ToJson()}};
      nlohmann::ordered_json by_state = nlohmann::ordered_json::object();
      for (const auto& [state, group] : states) by_state[state] = group.ToJson();
      report["states"] = by_state;
      if (options->json) {
        std::cout << report.dump(2) << "\n";
        return 0;
      }
      std::printf("# rrbench bench track: %s on %s\n\n", options->tracker.c_str(), options->bench.c_str());
      std::printf("%d episodes, %zu frames, %.1f FPS single-threaded (mean %.3f ms per frame)\n\n",
                  summary.episodes, all.frame_ms.size(), report["fps"].get<double>(), Mean(all.frame_ms));
      std::printf("| state | frames | median ms | mean ms |\n|---|---:|---:|---:|\n");
      std::printf("| all | %zu | %.3f | %.3f |\n", all.frame_ms.size(), Median(all.frame_ms), Mean(all.frame_ms));
      for (const auto& [state, group] : states) {
        std::printf("| %s | %zu | %.3f | %.3f |\n", state.c_str(), group.frame_ms.size(), Median(group.frame_ms),
                    Mean(group.frame_ms));
      }
      std::printf("\n| state | module | frames | median ms | mean ms |\n|---|---|---:|---:|---:|\n");
      for (const auto& [state, group] : states) {
        for (const auto& [module, ms] : group.module_ms) {
          std::printf("| %s | %s | %zu | %.3f | %.3f |\n", state.c_str(), module.c_str(), ms.size(), Median(ms),
                      Mean(ms));
        }
      }
      return 0;
    };
  });
}

}  // namespace rrbench::tools
