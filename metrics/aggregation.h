#pragma once

#include <map>
#include <string>
#include <vector>

#include "metrics/auc.h"
#include "metrics/frame_errors.h"
#include "metrics/recovery_events.h"
#include "metrics/state_honesty.h"

namespace rrbench::metrics {

/// Parameters of the scoring stage. Every threshold is here, none inside the evaluator.
struct ScoreOptions {
  /// Evaluated frames: visib_fract >= visib_threshold (the same frames for every method).
  double visib_threshold = 0.1;
  /// AUC upper limit and AR threshold as a share of the diameter (the paper: 0.1 d).
  double threshold_fraction = 0.1;
  /// The YCB-Video convention's absolute AUC limit in metres (0.1 m).
  double absolute_threshold = 0.1;
  AucMethod auc_method = AucMethod::kExact;
  EventOptions events;
  void Check() const;  ///< throws InputError for a threshold out of range
};

/// ADD and ADD-S scores of a set of frames, in percent.
struct AccuracyScores {
  int frames = 0;             ///< evaluated frames
  int missing = 0;            ///< of those, frames without an estimate (infinite error)
  double add_auc = 0.0;       ///< AUC of ADD / d up to threshold_fraction
  double add_ar = 0.0;        ///< share of frames with ADD < threshold_fraction * d
  double adds_auc = 0.0;
  double adds_ar = 0.0;
  double add_auc_absolute = 0.0;   ///< AUC of ADD in metres up to absolute_threshold
  double adds_auc_absolute = 0.0;
  /// The YCB-Video toolbox's numbers (evaluate_poses_keyframe.m), whatever the options: VOCap of
  /// the errors in metres up to an absolute kYcbvAucThresholdM = 0.1 m, the "ADD-S AUC" that
  /// PoseCNN-lineage papers report.
  double add_auc_ycbv = 0.0;
  double adds_auc_ycbv = 0.0;
};

/// The YCB-Video toolbox's AUC limit: 0.1 m, absolute (not a share of the diameter).
constexpr double kYcbvAucThresholdM = 0.1;

/// Frames tracked per second of tracker wall time: frames with a known time / their total time.
struct FpsScore {
  int frames = 0;
  double seconds = 0.0;
  double fps = 0.0;  ///< NaN when no frame has a time
};

/// Every score of one method.
struct MethodScores {
  std::string method;
  ScoreOptions options;
  std::vector<std::string> families;               ///< benchmark order
  std::map<int, std::string> object_names;         ///< obj_id -> name
  std::map<int, std::string> object_families;      ///< obj_id -> family
  std::map<int, AccuracyScores> objects;           ///< pooled over all frames of the object
  std::map<std::string, AccuracyScores> family_scores;  ///< pooled over the family's frames
  AccuracyScores mean;  ///< equal-weight mean of the families with evaluated frames (frames: total)
  std::map<std::string, FpsScore> family_fps;
  double mean_fps = 0.0;  ///< equal-weight mean of the families with timing; NaN if none
  std::vector<EventOutcome> event_outcomes;
  EventScores events;                              ///< pooled over all events (Table IV)
  std::map<std::string, EventScores> family_events;
  std::map<std::string, EventScores> kind_events;  ///< by EventKindName
  /// State honesty (every episode image, visible or not), per family and its equal-weight mean.
  std::map<std::string, StateHonesty> family_honesty;
  StateHonesty mean_honesty;
};

/// Scores of the `frames` (all evaluated; normalised by each frame's diameter).
AccuracyScores ScoreFrames(const std::vector<const FrameErrorRecord*>& frames, const ScoreOptions& options);

/// FPS of a set of records (every episode image, evaluated or not: the tracker ran on all).
FpsScore ScoreFps(const std::vector<const FrameErrorRecord*>& records);

/// The scoring stage: from one method's records (ComputeFrameErrors), the benchmark's families,
/// objects and events, every score. Objects without evaluated frames are left out of `objects`.
MethodScores ComputeScores(const std::string& method, const std::vector<FrameErrorRecord>& records,
                           const std::vector<std::string>& families, const std::map<int, ObjectInfo>& objects,
                           const std::vector<GtEvent>& events, const ScoreOptions& options);

}  // namespace rrbench::metrics
