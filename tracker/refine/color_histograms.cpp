#include "tracker/refine/color_histograms.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace rrbench {
namespace {

void Normalize(std::vector<float>& histogram) {
  double sum = 0.0;
  for (float v : histogram) sum += v;
  if (sum <= 0.0) return;
  for (float& v : histogram) v = static_cast<float>(v / sum);
}

}  // namespace

ColorHistograms::ColorHistograms(int bins_per_channel) {
  int bits = 0;
  while ((1 << bits) < bins_per_channel) ++bits;
  if (bins_per_channel < 2 || bins_per_channel > 64 || (1 << bits) != bins_per_channel) {
    throw std::invalid_argument("ColorHistograms: bins_per_channel must be a power of two in [2, 64]");
  }
  bits_ = bits;
  shift_ = 8 - bits;
  const size_t bins = size_t{1} << (3 * bits);
  foreground_.assign(bins, 0.0f);
  background_.assign(bins, 0.0f);
  posterior_.assign(bins, 0.5f);
  log_foreground_.assign(bins, std::log(0.5f));
  log_background_.assign(bins, std::log(0.5f));
}

void ColorHistograms::InitializeFromMask(const cv::Mat& bgr, const cv::Mat& mask, int ring_px) {
  CV_Assert(bgr.type() == CV_8UC3 && mask.type() == CV_8U && bgr.size() == mask.size());
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return;
  const cv::Rect ring =
      cv::Rect(box.x - ring_px, box.y - ring_px, box.width + 2 * ring_px, box.height + 2 * ring_px) &
      cv::Rect(0, 0, mask.cols, mask.rows);
  std::vector<cv::Point> foreground, background;
  for (int y = ring.y; y < ring.y + ring.height; ++y) {
    for (int x = ring.x; x < ring.x + ring.width; ++x) {
      (mask.at<uchar>(y, x) ? foreground : background).emplace_back(x, y);
    }
  }
  initialized_ = false;
  Update(bgr, foreground, background, 1.0);
}

void ColorHistograms::Update(const cv::Mat& bgr, const std::vector<cv::Point>& foreground,
                             const std::vector<cv::Point>& background, double rate) {
  auto blend = [&](std::vector<float>& histogram, const std::vector<cv::Point>& pixels) {
    if (pixels.empty()) return;
    std::vector<float> fresh(histogram.size(), 0.0f);
    for (const cv::Point& p : pixels) fresh[Bin(bgr.at<cv::Vec3b>(p))] += 1.0f;
    Normalize(fresh);
    const float r = initialized_ ? static_cast<float>(rate) : 1.0f;
    for (size_t i = 0; i < histogram.size(); ++i) histogram[i] = (1.0f - r) * histogram[i] + r * fresh[i];
  };
  blend(foreground_, foreground);
  blend(background_, background);
  if (!foreground.empty() && !background.empty()) initialized_ = true;
  RefreshPosterior();
}

void ColorHistograms::RefreshPosterior() {
  // A floor keeps unseen colours uncertain instead of certain background or foreground.
  const float floor = 1e-4f / 64.0f;
  for (size_t i = 0; i < posterior_.size(); ++i) {
    const float f = foreground_[i] + floor, b = background_[i] + floor;
    posterior_[i] = std::clamp(f / (f + b), 0.02f, 0.98f);
    log_foreground_[i] = std::log(posterior_[i]);
    log_background_[i] = std::log(1.0f - posterior_[i]);
  }
}

}  // namespace rrbench
