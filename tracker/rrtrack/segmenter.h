#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/core/frame.h"
#include "tracker/refine/mask_renderer.h"

namespace rrbench {

/// One frame's 2D observation of the target: the paper's propagated mask M_t and the
/// confidence signal of the segmenter that made it.
struct Segmentation {
  cv::Mat mask;          ///< CV_8U, frame size, 255 where the target is (M_t)
  int area = 0;          ///< |M_t| in full-resolution pixels
  /// H_t: mean binary entropy (bits) of the per-pixel foreground probability over M_t, in
  /// [0, 1]; 1 when the mask is empty. Low when the observation clearly supports the mask.
  double entropy = 1.0;
  /// Mean log-likelihood ratio (foreground over background) of the mask's pixels: how target-like
  /// it is; used to order the candidates of Search.
  double likelihood = 0.0;
  cv::Rect roi;          ///< full-resolution region that was segmented
  bool empty() const { return area == 0; }
};

/// The 2D observation module of RRTrack's closed loop (the paper's CUTIE; DESIGN.md's
/// `Segmenter` interface). It keeps its own appearance memory, written only when the tracker's
/// gates allow it (the paper's I_mem^short and I_mem^long): Propagate and Search leave the
/// appearance memory unchanged, so an unverified observation never teaches it. Single-threaded.
class Segmenter {
 public:
  virtual ~Segmenter() = default;
  /// Called once per frame before any Propagate or Search of it: a segmenter that follows the
  /// target from frame to frame (a box tracker) advances here. Does nothing by default.
  virtual void BeginFrame(const Frame& frame) { (void)frame; }
  /// The target's mask in `frame` near the silhouette predicted for it: `predicted` is the
  /// MaskRender of the predicted pose (its crop and grid, its depth), seen from
  /// `predicted_view_in_obj` (unit, object frame; it selects the long-term memory to read).
  /// The search window is the predicted crop widened by `search_margin_px` full-resolution
  /// pixels on each side. An empty prediction (object out of view) gives an empty mask.
  virtual Segmentation Propagate(const Frame& frame, const MaskRender& predicted,
                                 const Eigen::Vector3d& predicted_view_in_obj,
                                 double search_margin_px) = 0;
  /// Re-search over the whole frame when the target is lost: up to `max_candidates` masks of
  /// target-like regions, the most likely first; none when nothing looks like the target.
  virtual std::vector<Segmentation> Search(const Frame& frame, int max_candidates) = 0;
  /// Short-term memory write (I_mem^short): the colours of the propagated mask and its
  /// surroundings.
  virtual void WriteShortTerm(const Frame& frame, const Segmentation& observed) = 0;
  /// Long-term memory write (I_mem^long): the colours under the rendered mask of a verified pose
  /// (CV_8U, frame size), filed under the viewing direction of that pose (object frame, unit).
  virtual void WriteLongTerm(const Frame& frame, const cv::Mat& rendered_mask,
                             const Eigen::Vector3d& view_in_obj) = 0;
};

}  // namespace rrbench
