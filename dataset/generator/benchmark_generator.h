#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/episodes.h"
#include "dataset/annotation/scene_annotation.h"
#include "dataset/core/shard.h"
#include "dataset/scenarios/scenario_script.h"

namespace rrbench {

/// Progress of a benchmark generation, reported after every frame.
struct GenerateProgress {
  int64_t frames_done = 0;
  int64_t frames_total = 0;
  int videos_done = 0;
  int videos_total = 0;
};

/// Options of GenerateBenchmark (none changes the bytes written, except `seed`).
struct GenerateOptions {
  std::optional<uint64_t> seed;            ///< replaces the preset's seed
  int jobs = 1;                            ///< videos generated at once
  std::filesystem::path assets_dir;        ///< real meshes that replace procedural assets by name
  bool contact_sheets = true;              ///< contact_sheet.png in every scene folder
  /// Join shards only (GenerateBenchmark): render nothing, and refuse with InputError, naming
  /// them, when videos are not complete (a shard failed or still runs).
  bool merge = false;
  std::function<void(const GenerateProgress&)> progress;  ///< called from worker threads, serialised
};

/// Generates every video of `preset` into `out`: `<out>/<family>/<scene_id>/` BOP scene folders
/// with episodes.json (and a contact sheet), `<out>/models/` with the tracked objects' PLY files
/// and models_info.json, and `<out>/benchmark.json`, written last. Scene ids count from 1 over
/// the families in preset order. Video k draws everything from DeriveSeed(seed, scene id), so the
/// same preset and seed give the same bytes, whatever `jobs` is.
///
/// `out` must be missing, empty, or an unfinished or finished generation of the same preset and
/// seed (then complete frames are kept and the rest is made: a resumed run gives the same bytes
/// as an uninterrupted one). Anything else is refused with InputError, so nothing a user made is
/// overwritten.
BenchmarkInfo GenerateBenchmark(const Preset& preset, const std::filesystem::path& out, const GenerateOptions& options);

/// The scene ids of the videos that shard `shard` of the preset renders: the videos are
/// assigned by AssignShards over their render cost (frames x exposure passes x objects), so the
/// partition depends only on the preset and seed, and every shard computes it alone.
std::vector<int> ShardSceneIds(const Preset& preset, const GenerateOptions& options, const Shard& shard);

/// Renders the videos of shard `shard` (ShardSceneIds) into `out`, which is claimed as by
/// GenerateBenchmark, and nothing else: no episodes.json, models or benchmark.json, which need
/// every video and are written by GenerateBenchmark over the whole folder once every shard is
/// done (GenerateOptions::merge). Shards of the same preset and seed can run at once into the
/// same folder (each writes only its scene folders, every file atomically), and a shard rerun
/// resumes as GenerateBenchmark does. Returns the scene ids rendered.
std::vector<int> GenerateBenchmarkShard(const Preset& preset, const std::filesystem::path& out,
                                        const GenerateOptions& options, const Shard& shard);

}  // namespace rrbench
