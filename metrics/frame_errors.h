#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "metrics/ground_truth.h"
#include "metrics/pose_error.h"
#include "metrics/results_loading.h"

namespace rrbench::metrics {

/// An object model as the errors need it, in metres (for poses in metres: recovery logs,
/// diagnostics) and in the files' millimetres (for the error stage, which measures in the units
/// of BOP's files as bop_toolkit does, so that a tie at the threshold is decided the same way).
struct ObjectModel {
  ModelPoints points;         ///< metres
  double diameter = 0.0;      ///< metres (models_info.json)
  ModelPoints points_mm;      ///< the same points in millimetres, as the PLY stores them
  double diameter_mm = 0.0;   ///< millimetres, as models_info.json writes it
};

/// An object model built in code from points and diameter in metres (the millimetre copies are
/// 1000 times them). Precondition: as ModelPoints.
ObjectModel ObjectModelFromMetres(std::vector<Eigen::Vector3d> points, double diameter);

/// The error of one method on one image of one episode. Every image of every episode with a
/// ground-truth pose has a record, visible or not: the scoring stage picks the evaluated frames
/// (visib_fract threshold) and the event windows from them.
struct FrameErrorRecord {
  int scene_id = 0;
  int episode_id = 0;
  int im_id = 0;
  int obj_id = 0;
  std::string family;
  double visib_fract = 0.0;
  double diameter_mm = 0.0;   ///< millimetres
  bool has_estimate = false;  ///< false: the method gave no pose (errors infinite)
  /// Distances in millimetres (the files' unit; see ObjectModel), rotation error in radians;
  /// point recalls at point_threshold_fraction * diameter.
  PoseError error;
  double time_s = -1.0;       ///< tracker wall time of this frame, -1 when unknown
  std::string state;          ///< tracker state when the results say it
};

/// Parameters of the error stage (the scoring thresholds are not among them).
struct ErrorOptions {
  /// Point-level AR threshold as a share of the diameter (the paper: 0.1 d).
  double point_threshold_fraction = 0.1;
  void Check() const;  ///< throws InputError unless 0 < point_threshold_fraction
};

/// Errors of every episode image. `models` must hold every object of `truth.episodes`. Poses are
/// taken in millimetres: the translation as the file wrote it when the reader kept it
/// (`file_translation_mm`), else 1000 times the metres.
std::vector<FrameErrorRecord> ComputeFrameErrors(const GroundTruth& truth,
                                                 const std::map<int, ObjectModel>& models,
                                                 const MatchedResults& results,
                                                 const ErrorOptions& options);

/// CSV with a header line; `comment` (e.g. the signature) is written as a first `# ` line.
/// Infinite errors are written `inf`. Distances in millimetres, rotation errors in degrees.
void WriteFrameErrorsCsv(const std::vector<FrameErrorRecord>& records, const std::filesystem::path& path,
                         const std::string& comment);
/// Inverse of WriteFrameErrorsCsv; `comment` receives the comment line without `# `.
std::vector<FrameErrorRecord> ReadFrameErrorsCsv(const std::filesystem::path& path, std::string* comment = nullptr);

}  // namespace rrbench::metrics
