#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dataset/core/frame.h"
#include "dataset/core/mesh.h"
#include "dataset/core/model_info.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

/// What a tracker believes about its target in one frame (the paper's states, Fig. 2).
enum class TrackState {
  kTracking,    ///< local refinement from the previous pose
  kCorrecting,  ///< snap correction (paper Eq. 3-4) was applied this frame
  kLost,        ///< no reliable pose; the tracker may still output its last guess or nothing
  kRecovering,  ///< recovery candidates were tried this frame
};

/// "tracking", "correcting", "lost" or "recovering" (the names written to results JSONL).
std::string TrackStateName(TrackState state);

/// A tracker's output for one frame: a value, never an exception, for every expected outcome.
struct TrackResult {
  std::optional<Rigid3d> cam_from_obj;  ///< metres; empty when the tracker gives no pose
  TrackState state = TrackState::kTracking;
  double score = 0.0;                       ///< confidence in [0, 1] (ranker score)
  std::map<std::string, double> module_ms;  ///< wall time per module, milliseconds
  nlohmann::json signals = nlohmann::json::object();  ///< e.g. refiner residuals, P, S, H
};

/// The object a tracker follows: its mesh (object frame, metres) and its model info.
struct ObjectModel {
  Mesh mesh;
  ModelInfo info;
  /// Identifies the object in caches and logs, e.g. "obj_000003".
  std::string name = "object";
};

/// What a tracker receives once, at the first frame of its episode. This is all the ground
/// truth it ever sees.
struct TrackerInit {
  Frame frame;
  Rigid3d cam_from_obj;  ///< ground-truth pose in `frame`
  cv::Mat visible_mask;  ///< CV_8U, frame size, non-zero where the object is visible
};

/// A 6D pose tracker of one object through one episode (swappable: poseonly, rrtrack, ...).
///
/// Construction (by each implementation, or through MakeTracker) receives the object model and
/// the TrackerInit; a constructed tracker is ready to Track the following frames. A tracker is
/// single-threaded and not thread-safe; run several trackers in parallel, not one from several
/// threads.
class Tracker {
 public:
  virtual ~Tracker() = default;
  /// The name of the method in result tables, e.g. "poseonly".
  virtual std::string name() const = 0;
  /// Processes the next frame (same intrinsics as the first) and returns its estimate.
  virtual TrackResult Track(const Frame& frame) = 0;
};

}  // namespace rrbench
