#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "tracker/detect/box_tracker.h"
#include "tracker/rrtrack/segmenter.h"

namespace rrbench {

/// The box backbone of RRTrack's 2D stream (the paper's Table III, OSTrack's stand-in): a 2D box
/// tracker (OpenCV's CSRT, BoxTracker) follows the target, and another segmenter (the
/// colour-depth one) turns the box into a mask.
///
/// Propagate moves the predicted silhouette onto the box tracker's box (its box centre onto the
/// box's) when the two overlap, so that the mask is segmented where the box tracker sees the
/// target rather than where the pose predicts it; a prediction elsewhere (a recovery
/// hypothesis) is passed on unmoved. The box tracker is updated once per frame (BeginFrame)
/// and restarted on the verified mask's box when a short-term
/// write (a gated, verified observation) overlaps its box by less than restart_iou: the 6D loop
/// corrects the 2D tracker's drift. Search and the memory writes are the inner segmenter's.
class BoxSegmenter : public Segmenter {
 public:
  /// `inner` turns boxes into masks; the box tracker starts on `visible_mask`'s box in
  /// `first_frame`. Throws std::invalid_argument for an empty mask or a null inner segmenter.
  BoxSegmenter(std::unique_ptr<Segmenter> inner, const Frame& first_frame, const cv::Mat& visible_mask,
               const BoxTrackerOptions& options = {}, double restart_iou = 0.5);

  /// Moves the box tracker on to `frame`.
  void BeginFrame(const Frame& frame) override;
  Segmentation Propagate(const Frame& frame, const MaskRender& predicted, const Eigen::Vector3d& predicted_view_in_obj,
                         double search_margin_px) override;
  std::vector<Segmentation> Search(const Frame& frame, int max_candidates) override;
  void WriteShortTerm(const Frame& frame, const Segmentation& observed) override;
  void WriteLongTerm(const Frame& frame, const cv::Mat& rendered_mask, const Eigen::Vector3d& view_in_obj) override;

  /// The box tracker's box in the last frame it was updated on; empty when it had lost the target.
  const std::optional<cv::Rect>& box() const { return box_; }

 private:
  std::unique_ptr<Segmenter> inner_;
  BoxTracker box_tracker_;
  double restart_iou_;
  std::optional<cv::Rect> box_;
};

/// `render` with its grid moved by `offset_px` full-resolution pixels (rounded to grid pixels):
/// the same silhouette and depths seen elsewhere in the image.
MaskRender Shifted(const MaskRender& render, const Eigen::Vector2d& offset_px);

}  // namespace rrbench
