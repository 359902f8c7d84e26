#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rrbench {

/// One candidate object box found by a Detector.
struct Detection {
  /// The object's box (the box of the matched view's mask placed at the match), full-resolution
  /// pixels of the searched image; may reach beyond the image.
  cv::Rect2d box;
  int view = -1;          ///< the caller's id of the view it matched (AddView's `view`)
  int template_id = -1;   ///< the detector's template (one view has one per template scale)
  /// Size of the object in this image over its size in the view's source image (sqrt of box
  /// areas): > 1 when it appears larger, i.e. nearer, than when the view was taken.
  double scale = 1.0;
  double similarity = 0.0;  ///< template similarity in [0, 1] (LINE-MOD's percentage / 100)
  double color = 0.0;       ///< colour similarity with the view in [0, 1] (1 = same histogram)
  double score = 0.0;       ///< the combined score detections are ordered by, in [0, 1]
};

/// Outcome of adding one template: a value, with the reason when it was not added.
struct TemplateOutcome {
  bool added = false;
  int template_id = -1;  ///< when added
  double scale = 1.0;    ///< the template scale it was made for
  int features = 0;      ///< features asked for at the finest pyramid level (when added: found)
  std::string reason;    ///< why it was not added (empty when added)
};

/// Outcome of AddView: the view is usable when at least one of its templates was added.
struct ViewOutcome {
  bool added = false;
  std::vector<TemplateOutcome> templates;
  /// The reasons of the templates that were not added, joined ("; "); empty when all were.
  std::string Reason() const;
};

/// Finds an object in a whole image from views of it (stands in for CUTIE's whole-frame
/// re-finding and DINOv2 retrieval without a mask, docs/tracker.md). Swappable behaviour:
/// implementations report `name()`.
class Detector {
 public:
  virtual ~Detector() = default;
  virtual std::string name() const = 0;

  /// Adds a view of the object: `bgr` (CV_8UC3) and `mask` (CV_8U, its size, non-zero = object)
  /// of one image in which the object is seen well. `view` is the caller's id, reported back in
  /// each Detection. Expected failures (empty or tiny mask, too few features) are values with a
  /// reason; wrong image types or sizes throw std::invalid_argument.
  virtual ViewOutcome AddView(const cv::Mat& bgr, const cv::Mat& mask, int view) = 0;

  /// The best candidates inside `region` (full-resolution pixels, clipped to the image) of
  /// `bgr` (CV_8UC3), best first, for an object expected at about `expected_size_px`
  /// (sqrt of its box area, > 0) there. Empty when the detector has no view or finds nothing.
  virtual std::vector<Detection> Detect(const cv::Mat& bgr, const cv::Rect& region,
                                        double expected_size_px) const = 0;

  /// The linear resampling a Detect call applies for `expected_size_px` (searched pixels per
  /// image pixel along each axis): its cost grows with region area times its square.
  virtual double SearchFactor(double expected_size_px) const = 0;

  /// Views currently held.
  virtual int view_count() const = 0;
};

/// Intersection over union of two boxes; 0 when either is empty.
double BoxIou(const cv::Rect2d& a, const cv::Rect2d& b);

/// Greedy non-maximum suppression: `detections` in order (best first), a detection dropped
/// when its box overlaps a kept one by IoU > `max_iou`; at most `keep` kept.
std::vector<Detection> SuppressOverlaps(const std::vector<Detection>& detections, double max_iou, int keep);

}  // namespace rrbench
