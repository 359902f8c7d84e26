#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/detect/detector.h"
#include "tracker/detect/hue_saturation_histogram.h"

namespace rrbench {

/// Parameters of LineModDetector (docs/tracker.md, "Detector"). Sizes are the square root of a
/// box's area in pixels.
struct LineModDetectorOptions {
  /// Object size of a template at scale 1. A searched image is resampled so that the expected
  /// object has this size: small targets are up-sampled (LINE-MOD misses most objects under
  /// ~25 px), large ones down-sampled (cheaper).
  double canonical_size_px = 32.0;
  /// One template per scale and view (the object at canonical_size_px * scale), so that an
  /// object whose size differs from the expected one by these factors still matches.
  std::vector<double> template_scales = {0.8, 1.0, 1.25};
  double min_search_factor = 0.25;  ///< bounds of the search resampling factor
  double max_search_factor = 3.0;
  /// Colour-gradient features asked for at the finest pyramid level: this many per pixel of the
  /// template's object size, within [min_features, max_features] (LINE-MOD's default is 63,
  /// which more than half of small anchors cannot give). When a level gives fewer, the count
  /// is lowered by a third until min_features before the template is refused.
  double features_per_px = 1.0;
  int min_features = 16;
  int max_features = 63;
  double weak_threshold = 10.0;    ///< ColorGradient's gradient magnitude for quantisation
  double strong_threshold = 55.0;  ///< ColorGradient's gradient magnitude for features
  /// LINE-MOD similarity (in [0, 1]) a match needs. Alone it does not separate: 32-feature
  /// templates reach 0.9 on clutter; the colour re-rank does the rest.
  double min_similarity = 0.75;
  /// Best matches (after suppressing those overlapping a better one by IoU > 0.5) that get a
  /// colour score; the rest are dropped.
  int rerank_count = 20;
  /// score = (1 - color_weight) * similarity + color_weight * colour similarity.
  double color_weight = 0.5;
  double nms_iou = 0.3;    ///< final non-maximum suppression of detections
  int max_detections = 4;  ///< detections returned per call
  int max_views = 24;      ///< views kept; when full, the oldest is replaced
  int crop_padding_px = 6;  ///< context around a view's mask in its templates, template pixels

  /// Throws InputError naming `source` and the key for a value out of range.
  void Check(const std::string& source = "detector") const;
  nlohmann::json ToJson() const;
  /// Defaults overridden by the members of `json`; unknown keys and bad values throw InputError.
  static LineModDetectorOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// A Detector on OpenCV's LINE-MOD (`cv::linemod`, opencv_contrib's rgbd module) with its
/// colour-gradient modality only (LINE: LINE-MOD has no colour, and depth normals need depth
/// the far targets do not have). Each view gives one template per template scale, cut from the
/// view resampled to that size; a search resamples the region to the expected size, pads it to
/// the pyramid's divisibility (16 px: T = 4 and 8 on two levels, replicated border), matches,
/// places each view's mask box at the match (LINE-MOD reports the feature box), keeps the best
/// rerank_count, scores their colour (HueSaturationHistogram under the view's mask against the
/// view's) and returns the best after non-maximum suppression. Deterministic (ties broken by
/// template, row, column); single-threaded when OpenCV's thread count is 1.
class LineModDetector : public Detector {
 public:
  explicit LineModDetector(const LineModDetectorOptions& options = {});
  ~LineModDetector() override;
  LineModDetector(LineModDetector&&) noexcept;
  LineModDetector& operator=(LineModDetector&&) noexcept;

  std::string name() const override { return "linemod"; }
  /// Reasons a template is refused, each naming the template scale: an empty mask; an object
  /// box under 3 px a side; a pyramid level with fewer colour-gradient features than asked even
  /// at min_features (with how many it has); cv::linemod refusing it after that check.
  ViewOutcome AddView(const cv::Mat& bgr, const cv::Mat& mask, int view) override;
  std::vector<Detection> Detect(const cv::Mat& bgr, const cv::Rect& region,
                                double expected_size_px) const override;
  double SearchFactor(double expected_size_px) const override;
  int view_count() const override;
  int template_count() const;
  const LineModDetectorOptions& options() const { return options_; }

 private:
  struct Impl;
  LineModDetectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rrbench
