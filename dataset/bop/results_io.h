#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/core/rigid3.h"

namespace rrbench {

/// Tolerance on |R^T R - I| (max entry) and |det R - 1| for rotations of results in memory
/// (files go through CheckFileRotation, which projects near-rotations, so theirs pass).
constexpr double kResultsRotationTolerance = 1e-3;

/// A tracker's output for one object in one image.
struct FrameResult {
  int scene_id = 0;
  int im_id = 0;
  int obj_id = 0;
  double score = 0.0;
  std::optional<Rigid3d> cam_from_obj;  ///< metres; empty when the tracker gave no pose
  /// t exactly as a BOP CSV or JSONL file writes it (millimetres), set by their readers: the
  /// evaluation measures distances in the files' millimetres, as bop_toolkit does.
  std::optional<Eigen::Vector3d> file_translation_mm;
  /// The file's R was a near-rotation, projected onto the nearest rotation (CheckFileRotation).
  bool rotation_projected = false;
  double time_s = -1.0;                 ///< tracker wall time for this image, -1 if unknown
  // Per-frame JSONL only (not in the BOP CSV):
  int episode_id = -1;
  std::string state;                       ///< tracker state, e.g. "tracking", "lost"
  std::map<std::string, double> module_ms; ///< per-module timings in milliseconds
  nlohmann::json signals = nlohmann::json::object();  ///< e.g. {"P":…, "S":…, "H":…}
};

/// Reads a BOP results CSV (`scene_id,im_id,obj_id,score,R,t,time`; R row-major, t in mm, time in
/// s) with or without its header line. Throws InputError naming the file and line for a wrong
/// column count, a number that does not parse or is not finite, or a matrix that is clearly not
/// a rotation; near-rotations (results are often written with few decimals) are projected and
/// flagged (CheckFileRotation).
std::vector<FrameResult> ReadBopResultsCsv(const std::filesystem::path& path);
/// Writes results with a pose as a BOP results CSV, atomically (rows without a pose are left out,
/// as BOP has no way to say "no estimate").
void WriteBopResultsCsv(const std::vector<FrameResult>& results, const std::filesystem::path& path);

/// Reads the per-frame JSONL (one JSON object per line, docs/episode_format.md); rotations as
/// ReadBopResultsCsv.
std::vector<FrameResult> ReadResultsJsonl(const std::filesystem::path& path);
/// Writes the per-frame JSONL atomically.
void WriteResultsJsonl(const std::vector<FrameResult>& results, const std::filesystem::path& path);

}  // namespace rrbench
