#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dataset/core/shard.h"

namespace rrbench::tools {

/// What `rrbench track` does, as options (also used by `rrbench run`).
struct TrackOptions {
  std::string bench;    ///< benchmark folder
  std::string tracker;  ///< tracker type
  std::string config;   ///< optional JSON file of tracker options
  std::string out;      ///< results folder
  std::string cache;    ///< viewpoint-model cache folder; "" = out/viewpoint_models
  int jobs = 1;         ///< episodes at once; each tracker single-threaded
  /// Track only this shard's episodes (AssignShards over their frame counts), each written
  /// to out/episodes/ as it finishes; episodes found there complete are kept (a rerun resumes).
  /// 0/1 is a shard too (every episode, as parts), so an array of one job works as any other.
  std::optional<Shard> shard;
  /// Join the shards' out/episodes/ into the results files; track nothing, and refuse with
  /// InputError, naming them, when episodes are missing.
  bool merge = false;
};

struct TrackSummary {
  int episodes = 0;
  int64_t frames = 0;
  double fps = 0.0;  ///< tracked frames per second of tracker wall time
  std::filesystem::path results_path;
};

/// Tracks every episode of the benchmark (parallel over episodes, progress on stderr) and writes
/// out/results.jsonl, out/results_bop.csv and out/config.json. Throws InputError for bad input.
/// With a shard it writes only out/episodes/ (one results part per episode and
/// tracker.json, the resolved config the parts belong to, which later shards must match); with
/// `merge` it joins those parts into the same three files, byte for byte what one unsharded run
/// writes except the wall times (time_s, module_ms), which differ between any two runs.
TrackSummary TrackBenchmark(const TrackOptions& options);

}  // namespace rrbench::tools
