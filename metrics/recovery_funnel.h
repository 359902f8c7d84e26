#pragma once

#include <array>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metrics/frame_errors.h"
#include "metrics/ground_truth.h"
#include "metrics/results_loading.h"

namespace rrbench::metrics {

/// Parameters of the recovery funnel (docs/metrics.md, "Recovery funnel").
struct FunnelOptions {
  int window = 10;                   ///< the event success window: images r .. r + window - 1
  double region_iou = 0.5;           ///< a region is on the target: IoU with bbox_visib >= this
  double threshold_fraction = 0.1;   ///< a hypothesis is correct: ADD-S < this * diameter
  void Check() const;                ///< throws InputError for a value out of range
};

/// How far one event's reappearance window got through the tracker's logged recovery work
/// (signals.recovery, docs/episode_format.md). Each stage is counted on its own: some
/// hypothesis of some frame of the window.
struct FunnelOutcome {
  int scene_id = 0;
  int event_id = 0;
  std::string family;
  int frames_with_work = 0;   ///< window frames with a recovery log
  int hypotheses = 0;         ///< logged hypotheses in the window
  bool region = false;        ///< a candidate region overlaps the visible box (IoU >= region_iou)
  bool before = false;        ///< a hypothesis within threshold before refinement
  bool after = false;         ///< a hypothesis within threshold after refinement
  bool accepted = false;      ///< an accepted hypothesis, correct after refinement
};

/// Events reaching each stage.
struct FunnelCounts {
  int events = 0;
  int with_work = 0;
  int region = 0;
  int before = 0;
  int after = 0;
  int accepted = 0;
};

struct RecoveryFunnel {
  std::vector<FunnelOutcome> outcomes;  ///< one per event, in truth.events order
  FunnelCounts all;
  std::map<std::string, FunnelCounts> families;
};

/// Intersection over union of two [x, y, width, height] boxes; 0 when either is empty.
double BoxIou(const std::array<int, 4>& a, const std::array<int, 4>& b);

/// Whether ADD-S(gt, estimate) < threshold (metres), exactly, stopping as soon as it is decided.
bool AddSBelow(const ModelPoints& model, const Rigid3d& gt_cam_from_obj, const Rigid3d& estimate_cam_from_obj,
               double threshold);

/// A pose as signals.recovery logs it: [rx, ry, rz, tx, ty, tz], rotation vector (radians) and
/// translation (metres) of cam_from_obj; nothing unless it is 6 finite numbers.
std::optional<Rigid3d> ParseLoggedPose(const nlohmann::json& value);

/// Scores every event of `truth`. `models` must hold each object whose events have logged work
/// in their window; throws InputError (naming `source`) for a malformed signals.recovery.
RecoveryFunnel ComputeRecoveryFunnel(const GroundTruth& truth, const std::map<int, ObjectModel>& models,
                                     const MatchedResults& results, const FunnelOptions& options,
                                     const std::string& source);

/// The objects whose events have logged recovery work in their window (the models to load).
std::set<int> FunnelObjects(const GroundTruth& truth, const MatchedResults& results, const FunnelOptions& options);

nlohmann::ordered_json FunnelToJson(const RecoveryFunnel& funnel, const std::vector<std::string>& families);

/// The counts of FunnelToJson's output read back (`all` and `families`; the per-event outcomes
/// are left empty). Throws InputError naming `file` for a malformed document.
RecoveryFunnel FunnelCountsFromJson(const nlohmann::json& document, const std::string& file);

}  // namespace rrbench::metrics
