#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rrbench::tools {

/// What `rrbench diagnose refiner` measures: how far the pose refiner can hold an object on a
/// benchmark's own frames, separated from what the tracking loop hands it. On sampled frames of
/// every episode the refiner starts from
///   - `truth`: the frame's ground truth (precision: can it stay on the object at all?),
///   - `previous_truth`: the previous frame's ground truth (the benchmark's real inter-frame motion),
///   - `constant_velocity`: the constant-velocity extrapolation of the two previous ground truths,
///   - `perturbed_<deg>deg_<d>d`: the truth turned by <deg> degrees about a random axis (object frame)
///     and moved by <d> object diameters in a random direction (camera frame), the basin's width.
/// The colour model is the one a perfect tracker would hold: initialised on the episode's first frame
/// and its visible mask, then updated at the previous frame's ground truth before each sample.
/// Ground truth is used here by the diagnosis only, never by a tracker.
struct RefinerBasinOptions {
  int stride = 10;                  ///< sample every stride-th frame of an episode
  int max_samples_per_episode = 40; ///< at most this many samples per episode (evenly the first ones)
  double min_visib_fract = 0.1;     ///< frames below are not evaluated frames and are skipped
  /// Perturbation sizes, pairwise: rotation in degrees and translation in object diameters.
  std::vector<double> perturbation_degrees = {5.0, 10.0, 20.0, 40.0};
  std::vector<double> perturbation_diameters = {0.05, 0.1, 0.2, 0.4};
  uint64_t seed = 1;  ///< perturbation directions
  /// Tracker-style config: its "refiner" and "viewpoint_model" objects (other keys rejected).
  nlohmann::json config = nlohmann::json::object();
  std::filesystem::path cache;  ///< viewpoint-model cache folder; empty = build in memory

  /// Throws InputError for a non-positive stride or sample count, a visibility outside [0, 1],
  /// perturbation lists of different lengths or negative sizes.
  void Check() const;
};

/// One cell of the study: frames of one family (or "all"), one visibility bin (or "all"), one start.
struct RefinerBasinCell {
  std::string family;
  std::string visib_bin;  ///< "all", or "[lo, hi)" of visib_fract
  std::string start;      ///< truth, previous_truth, constant_velocity, perturbed_...
  int frames = 0;
  int start_correct = 0;    ///< the start itself already below 0.1 d ADD-S
  int refined_correct = 0;  ///< after refinement below 0.1 d ADD-S
  double median_start_adds_d = 0.0;    ///< median ADD-S / d of the starts
  double median_refined_adds_d = 0.0;  ///< median ADD-S / d after refinement
};

struct RefinerBasinReport {
  std::filesystem::path bench;
  int episodes = 0;
  int samples = 0;  ///< sampled frames (each refined from every start)
  std::vector<RefinerBasinCell> cells;  ///< families then "all"; bins "all" first; starts in order

  nlohmann::ordered_json ToJson() const;
  /// Two tables: per family and start (all bins), then per family, bin and the three
  /// ground-truth-derived starts.
  std::string ToMarkdown() const;
};

/// Runs the study over every episode of the benchmark at `bench` (benchmark.json, models/,
/// scene folders with scene_gt_info.json). `progress(done, total)` is called after each episode.
/// Deterministic: the same benchmark and options give the same report. Throws InputError for a
/// missing or malformed file, or a scene without scene_gt_info.json.
RefinerBasinReport RunRefinerBasin(const std::filesystem::path& bench, const RefinerBasinOptions& options,
                                   const std::function<void(int, int)>& progress = {});

}  // namespace rrbench::tools
