#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace rrbench {

/// Foreground and background colour histograms over quantised BGR (ICG/M3T's colour model):
/// `bins_per_channel`^3 bins each, normalised to sum 1, with the per-bin posterior
/// P(foreground | colour) = h_f / (h_f + h_b) kept in a lookup table.
class ColorHistograms {
 public:
  /// Precondition: bins_per_channel is a power of two in [2, 64].
  explicit ColorHistograms(int bins_per_channel = 16);

  /// Replaces both histograms: foreground from the pixels of `mask` (CV_8U, non-zero = object),
  /// background from the pixels outside it within `ring_px` of its bounding box. `bgr` is
  /// CV_8UC3 of the mask's size. Leaves the model uninitialised when the mask is empty.
  void InitializeFromMask(const cv::Mat& bgr, const cv::Mat& mask, int ring_px);

  /// Blends new observations in: h <- (1 - rate) h + rate h_new for each side that has pixels.
  /// Pixels are (x, y) positions in `bgr`. The first update of an uninitialised model sets it.
  void Update(const cv::Mat& bgr, const std::vector<cv::Point>& foreground,
              const std::vector<cv::Point>& background, double rate);

  bool initialized() const { return initialized_; }
  int bin_count() const { return static_cast<int>(foreground_.size()); }
  /// Bin of a BGR colour.
  int Bin(const cv::Vec3b& bgr) const {
    return ((bgr[0] >> shift_) << (2 * bits_)) | ((bgr[1] >> shift_) << bits_) | (bgr[2] >> shift_);
  }
  /// P(foreground | colour) in (0, 1); 0.5 while uninitialised.
  float ForegroundPosterior(const cv::Vec3b& bgr) const { return posterior_[Bin(bgr)]; }
  float ForegroundPosteriorOfBin(int bin) const { return posterior_[bin]; }
  /// log P(foreground | colour) and log P(background | colour) of a colour's bin.
  float LogForeground(const cv::Vec3b& bgr) const { return log_foreground_[Bin(bgr)]; }
  float LogBackground(const cv::Vec3b& bgr) const { return log_background_[Bin(bgr)]; }
  /// Normalised histogram values of a bin.
  float foreground(int bin) const { return foreground_[bin]; }
  float background(int bin) const { return background_[bin]; }

 private:
  void RefreshPosterior();

  int bits_ = 4;
  int shift_ = 4;
  bool initialized_ = false;
  std::vector<float> foreground_, background_, posterior_, log_foreground_, log_background_;
};

}  // namespace rrbench
