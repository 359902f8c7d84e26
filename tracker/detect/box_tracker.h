#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace rrbench {

/// Parameters of BoxTracker.
struct BoxTrackerOptions {
  /// CSRT's peak-to-sidelobe ratio under which it reports the target lost (OpenCV's default).
  double psr_threshold = 0.035;
  /// A box is initialised at least this many pixels a side (OpenCV's trackers need a few pixels
  /// of texture); a smaller one is grown about its centre.
  int min_side_px = 8;

  /// Throws InputError naming `source` and the key for a value out of range.
  void Check(const std::string& source = "box_tracker") const;
  nlohmann::json ToJson() const;
  /// Defaults overridden by the members of `json`; unknown keys and bad values throw InputError.
  static BoxTrackerOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// A 2D single-object box tracker, OpenCV's CSRT (`cv::TrackerCSRT`: a discriminative
/// correlation filter with channel and spatial reliability, from the tracking module; stands in
/// for OSTrack and the 2D tracker of RGBTrack, docs/tracker.md): initialised on a box, it follows
/// the box frame to frame and says when it has lost it. (KCF was tried: on a patch moving 4 px a
/// frame it reported each frame the box of the frame before.) Deterministic; single-threaded when
/// OpenCV's thread count is 1.
class BoxTracker {
 public:
  explicit BoxTracker(const BoxTrackerOptions& options = {});
  ~BoxTracker();
  BoxTracker(BoxTracker&&) noexcept;
  BoxTracker& operator=(BoxTracker&&) noexcept;

  /// (Re-)starts on `box` of `bgr` (CV_8UC3); the box is clipped to the image and grown to
  /// min_side_px. Throws std::invalid_argument for an image of the wrong type or a box that
  /// does not overlap it.
  void Init(const cv::Mat& bgr, const cv::Rect& box);
  /// The box in `bgr`, the image following the last one; empty when the tracker lost the
  /// target or was never initialised (it then stays uninitialised until Init).
  std::optional<cv::Rect> Update(const cv::Mat& bgr);
  bool initialised() const;
  const BoxTrackerOptions& options() const { return options_; }

 private:
  struct Impl;
  BoxTrackerOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rrbench
