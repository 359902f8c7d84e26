#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "tracker/baselines/pose_kalman.h"
#include "tracker/core/tracker.h"
#include "tracker/detect/box_tracker.h"
#include "tracker/detect/linemod_detector.h"
#include "tracker/detect/posed_detector.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/refine/ranker.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench {

/// Options of the RGBTrack-style baseline (docs/tracker.md, "rgbtrack").
struct RGBTrackOptions {
  ViewpointModelOptions viewpoint_model;
  PoseRefinerOptions refiner;
  MaskRendererOptions mask_renderer;
  RankerOptions ranker;
  BoxTrackerOptions box_tracker;
  PoseKalmanOptions kalman;
  LineModDetectorOptions detector;
  bool update_appearance = true;  ///< blend the colour model at each well-tracked pose
  /// A refined pose is kept (tracking) while its silhouette's box overlaps the 2D box by this
  /// IoU and its ranker score reaches lost_below_score; otherwise the tracker re-initialises
  /// (RGBTrack compares the refined translation with the mask's).
  double min_box_iou = 0.3;
  double lost_below_score = 0.1;
  /// A pose that scores this well is kept even when the box disagrees: the box tracker drifted
  /// (onto the arm that holds the object, say) and restarts on the pose's silhouette.
  double box_reset_score = 0.7;
  /// A re-initialisation (from the box or the detector) is accepted at this ranker score (chosen
  /// on dev among 0.3 and 0.5: MEAN ADD-S AR 43.4 -> 44.4, silent failures 25.3 -> 17.3%).
  double reinit_min_score = 0.5;
  /// Frames between the detector views written while tracking, and the score they need.
  int view_interval = 10;
  double view_min_score = 0.5;
  /// With no box, the detector searches a square of this many target sizes about the
  /// prediction every frame, and the whole frame every full_frame_interval frames.
  double search_region_sizes = 6.0;
  int full_frame_interval = 5;
  /// With no box, the Kalman prediction is output (state lost) for this many frames, then held.
  int max_coast_frames = 5;

  void Check(const std::string& source = "rgbtrack") const;
  nlohmann::json ToJson() const;
  static RGBTrackOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// The RGBTrack-style tracker (the paper's third baseline; GreatenAnoymous/RGBTrack): a 2D box
/// tracker (OpenCV's CSRT) follows the target; the pose refiner starts each frame from a
/// constant-velocity Kalman filter's prediction re-centred on the box; a state machine keeps
/// tracking while the refined silhouette agrees with the box, re-initialises from the box
/// (prediction, newest detector view and last rotation, the best ranked) when it does not,
/// and re-finds the target with the LINE-MOD detector when the box tracker loses it, restarting
/// the box tracker there. Never sees ground truth beyond the first frame.
class RGBTrackTracker : public Tracker {
 public:
  RGBTrackTracker(const ObjectModel& object, const TrackerInit& init, const RGBTrackOptions& options,
                  std::shared_ptr<const ViewpointModel> viewpoint_model);
  ~RGBTrackTracker() override;

  std::string name() const override { return "rgbtrack"; }
  TrackResult Track(const Frame& frame) override;

 private:
  struct Candidate;
  /// Refines `initial`, renders and ranks it; its silhouette's box and IoU with `box` (if any).
  Candidate Evaluate(const Frame& frame, const Rigid3d& initial, const std::optional<cv::Rect>& box,
                     TrackResult& result) const;
  /// The prediction moved onto the box: its origin where the last good pose's sat relative to
  /// its silhouette's box, at the predicted depth.
  Rigid3d Recentre(const Rigid3d& predicted, const cv::Rect& box, const Intrinsics& k) const;
  /// A pose kept: the filter, the box tracker's box offset, the appearance and views updated.
  void Keep(const Frame& frame, const Candidate& candidate, bool reinitialised, TrackResult& result);
  TrackResult Redetect(const Frame& frame, const Rigid3d& predicted, TrackResult result);
  /// Restarts the box tracker on `box` (timed into `result`); false, and nothing done, when the
  /// box lies wholly outside the image.
  bool RestartBoxTracker(const Frame& frame, const cv::Rect& box, TrackResult& result);

  RGBTrackOptions options_;
  double diameter_;
  double bounding_radius_;
  PoseRefiner refiner_;
  MaskRenderer mask_renderer_;
  Ranker ranker_;
  BoxTracker box_tracker_;
  PoseKalman kalman_;
  PosedDetector detector_;
  Rigid3d last_good_;
  /// The projected origin minus the silhouette box centre of the last good pose, in box sizes.
  Eigen::Vector2d origin_offset_ = Eigen::Vector2d::Zero();
  double last_size_px_ = 0.0;  ///< sqrt of the last good silhouette box's area
  bool good_ = true;           ///< RGBTrack's track_good: the last pose agreed with the box
  int frame_index_ = 0;
  int last_view_frame_ = 0;
  int lost_frames_ = 0;        ///< consecutive frames without a box
  std::optional<Rigid3d> coast_;  ///< the pose output while coasting
};

}  // namespace rrbench
