#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace rrbench {

/// A colour histogram of masked pixels that tolerates shading: hue (12 bins) x saturation
/// (3 bins) for coloured pixels, and 3 brightness bins for greys (saturation below 40 of 255,
/// where hue is noise). Normalised to sum 1; empty when no pixel was counted.
class HueSaturationHistogram {
 public:
  static constexpr int kHueBins = 12;
  static constexpr int kSaturationBins = 3;
  static constexpr int kGreyBins = 3;
  static constexpr int kBins = kHueBins * kSaturationBins + kGreyBins;

  HueSaturationHistogram() = default;
  /// The histogram of the pixels of `bgr` (CV_8UC3) where `mask` (CV_8U, same size) is non-zero.
  /// Throws std::invalid_argument for other types or sizes.
  HueSaturationHistogram(const cv::Mat& bgr, const cv::Mat& mask);

  bool empty() const { return pixels_ == 0; }
  int pixels() const { return pixels_; }
  /// Bhattacharyya coefficient sum_i sqrt(p_i q_i) in [0, 1]: 1 for the same histogram; 0 when
  /// either is empty.
  double Similarity(const HueSaturationHistogram& other) const;

 private:
  std::vector<double> bins_ = std::vector<double>(kBins, 0.0);
  int pixels_ = 0;
};

}  // namespace rrbench
