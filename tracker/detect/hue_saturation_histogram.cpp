#include "tracker/detect/hue_saturation_histogram.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace rrbench {

HueSaturationHistogram::HueSaturationHistogram(const cv::Mat& bgr, const cv::Mat& mask) {
  if (bgr.type() != CV_8UC3 || mask.type() != CV_8U || bgr.size() != mask.size()) {
    throw std::invalid_argument("HueSaturationHistogram: expected CV_8UC3 colour and a CV_8U mask of its size");
  }
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);  // H in [0, 180), S and V in [0, 255]
  constexpr int kGreySaturation = 40;
  for (int y = 0; y < hsv.rows; ++y) {
    const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
    const uchar* inside = mask.ptr<uchar>(y);
    for (int x = 0; x < hsv.cols; ++x) {
      if (!inside[x]) continue;
      const int hue = row[x][0], saturation = row[x][1], value = row[x][2];
      int bin;
      if (saturation < kGreySaturation) {
        bin = kHueBins * kSaturationBins + std::min(kGreyBins - 1, value * kGreyBins / 256);
      } else {
        const int hue_bin = std::min(kHueBins - 1, hue * kHueBins / 180);
        const int saturation_bin =
            std::min(kSaturationBins - 1, (saturation - kGreySaturation) * kSaturationBins / (256 - kGreySaturation));
        bin = hue_bin * kSaturationBins + saturation_bin;
      }
      bins_[bin] += 1.0;
      ++pixels_;
    }
  }
  if (pixels_ > 0) {
    for (double& value : bins_) value /= pixels_;
  }
}

double HueSaturationHistogram::Similarity(const HueSaturationHistogram& other) const {
  if (empty() || other.empty()) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < kBins; ++i) sum += std::sqrt(bins_[i] * other.bins_[i]);
  return std::min(1.0, sum);
}

}  // namespace rrbench
