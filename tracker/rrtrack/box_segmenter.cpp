#include "tracker/rrtrack/box_segmenter.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tracker/core/mask_statistics.h"
#include "tracker/detect/detector.h"

namespace rrbench {
MaskRender Shifted(const MaskRender& render, const Eigen::Vector2d& offset_px) {
  MaskRender shifted = render;
  const int dx = static_cast<int>(std::lround(offset_px.x() * render.scale));
  const int dy = static_cast<int>(std::lround(offset_px.y() * render.scale));
  shifted.roi_scaled.x += dx;
  shifted.roi_scaled.y += dy;
  shifted.intrinsics.cx += dx;  // the grid's camera moves with it (content fixed on the grid)
  shifted.intrinsics.cy += dy;
  return shifted;
}

BoxSegmenter::BoxSegmenter(std::unique_ptr<Segmenter> inner, const Frame& first_frame, const cv::Mat& visible_mask,
                           const BoxTrackerOptions& options, double restart_iou)
    : inner_(std::move(inner)), box_tracker_(options), restart_iou_(restart_iou) {
  if (!inner_) throw std::invalid_argument("BoxSegmenter: no inner segmenter");
  if (visible_mask.empty() || cv::countNonZero(visible_mask) == 0) {
    throw std::invalid_argument("BoxSegmenter: an empty first mask");
  }
  box_ = cv::boundingRect(visible_mask);
  box_tracker_.Init(first_frame.rgb, *box_);
}

void BoxSegmenter::BeginFrame(const Frame& frame) {
  inner_->BeginFrame(frame);
  box_ = box_tracker_.Update(frame.rgb);
}

Segmentation BoxSegmenter::Propagate(const Frame& frame, const MaskRender& predicted,
                                     const Eigen::Vector3d& predicted_view_in_obj, double search_margin_px) {
  if (!box_ || predicted.empty()) return inner_->Propagate(frame, predicted, predicted_view_in_obj, search_margin_px);
  const cv::Rect silhouette = SilhouetteBox(predicted);
  const int grow_x = box_->width, grow_y = box_->height;
  const cv::Rect near(box_->x - grow_x, box_->y - grow_y, box_->width + 2 * grow_x, box_->height + 2 * grow_y);
  if ((silhouette & near).empty()) return inner_->Propagate(frame, predicted, predicted_view_in_obj, search_margin_px);
  const Eigen::Vector2d offset = RectCentre(*box_) - RectCentre(silhouette);
  return inner_->Propagate(frame, Shifted(predicted, offset), predicted_view_in_obj, search_margin_px);
}

std::vector<Segmentation> BoxSegmenter::Search(const Frame& frame, int max_candidates) {
  return inner_->Search(frame, max_candidates);
}

void BoxSegmenter::WriteShortTerm(const Frame& frame, const Segmentation& observed) {
  inner_->WriteShortTerm(frame, observed);
  if (observed.empty()) return;
  const cv::Rect verified = cv::boundingRect(observed.mask);
  if (!box_ || BoxIou(*box_, verified) < restart_iou_) {
    box_tracker_.Init(frame.rgb, verified);
    box_ = verified;
  }
}

void BoxSegmenter::WriteLongTerm(const Frame& frame, const cv::Mat& rendered_mask, const Eigen::Vector3d& view_in_obj) {
  inner_->WriteLongTerm(frame, rendered_mask, view_in_obj);
}

}  // namespace rrbench
