#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "dataset/core/frame.h"
#include "dataset/core/rigid3.h"
#include "tracker/detect/detector.h"

namespace rrbench {

/// What turning a detection of one view into a pose needs of that view.
struct PosedView {
  /// The view's rotation with viewpoint compensation undone (as if its origin were on the axis).
  Eigen::Matrix3d centred_rotation = Eigen::Matrix3d::Identity();
  /// The projected origin minus the mask box centre, in units of the box size (sqrt area).
  Eigen::Vector2d origin_offset = Eigen::Vector2d::Zero();
  double origin_depth = 0.0;  ///< the origin's z, metres
  double focal_px = 0.0;      ///< the view's camera fx: the scale of a detection is relative to it
  /// The origin's z minus the median measured depth in the mask; NaN without depth.
  double depth_offset = std::numeric_limits<double>::quiet_NaN();
};

/// A Detector whose views carry the pose they were seen at, so that each detection becomes a
/// pose hypothesis (RRTrack's recovery, the rgbtrack and gigapose baselines): the view's
/// rotation moved to the box with viewpoint compensation, the origin where the view's sat
/// relative to its box, its depth from the surface measured in the box or, without one, from
/// the detection's scale (and the ratio of the two cameras' focal lengths: views may be renders
/// of another camera). Single-threaded, like the Detector it holds.
class PosedDetector {
 public:
  explicit PosedDetector(std::unique_ptr<Detector> detector);

  /// Adds the object seen in `frame` under `mask` (CV_8U, frame size) at `cam_from_obj` as a
  /// view; not added (a value with the reason) when the origin is not in front of the camera
  /// or the detector refuses the view.
  ViewOutcome AddView(const Frame& frame, const cv::Mat& mask, const Rigid3d& cam_from_obj);

  /// The pose `detection` (of one of this detector's views) puts the object at in `frame`:
  /// `default_depth_offset` (metres from the visible surface to the origin) stands in for a
  /// view seen without depth. Empty when no positive depth results.
  std::optional<Rigid3d> PoseOf(const Detection& detection, const Frame& frame, double default_depth_offset) const;

  const Detector& detector() const { return *detector_; }
  /// The views, by the id Detection::view reports.
  const std::vector<PosedView>& views() const { return views_; }
  int view_count() const { return static_cast<int>(views_.size()); }

 private:
  std::unique_ptr<Detector> detector_;
  std::vector<PosedView> views_;
};

/// The measured depth of the surface in the central half of `box` closest to `guess` (the
/// median of the measurements within 40% of it); 0 when none is or `depth` is empty.
double SurfaceDepthNear(const cv::Mat& depth, const cv::Rect2d& box, double guess);

}  // namespace rrbench
