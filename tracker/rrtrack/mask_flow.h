#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

namespace rrbench {

/// Parameters of MaskFlow. "px" are full-resolution pixels.
struct MaskFlowOptions {
  /// The crop: the mask's bounding box grown on each side by this many box sizes (the larger
  /// side) and at least min_margin_px, so that a target moving that far stays inside.
  double margin_box_sizes = 0.75;
  double min_margin_px = 24.0;
  /// The crop is resampled so that its larger side is at most this many pixels (DIS is
  /// coarse-to-fine; a finer grid buys little on a smooth displacement and costs quadratically).
  int max_crop_px = 160;
  /// DIS's preset: 0 ultrafast, 1 fast, 2 medium (cv::DISOpticalFlow::PRESET_*).
  int preset = 1;
  /// DIS's finest pyramid level (0: the crop's own resolution). The presets' 1-2 leave too few
  /// levels on a crop of 100-160 px to follow 10-20 px of motion.
  int finest_scale = 0;
  /// A displacement needs at least this many mask pixels with flow on the working grid.
  int min_samples = 12;

  void Check(const std::string& source = "mask_flow") const;
  nlohmann::json ToJson() const;
  static MaskFlowOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// Where the target's pixels moved between two frames.
struct MaskMotion {
  bool valid = false;
  Eigen::Vector2d displacement_px = Eigen::Vector2d::Zero();  ///< median flow over the mask
  /// Median absolute deviation of the flow over the mask about the displacement (px, the larger
  /// of x and y): how coherently the mask moved.
  double spread_px = 0.0;
  int samples = 0;  ///< mask pixels of the working grid the median is taken over
};

/// The 2D stream's motion prior: dense optical flow (OpenCV's cv::DISOpticalFlow) from the
/// previous frame to the current one on a crop about the previous mask, summarised as the
/// median displacement of the mask's pixels, started from an expected displacement. Deterministic; `rrbench track` runs OpenCV on one
/// thread per tracker (cv::setNumThreads(1)).
class MaskFlow {
 public:
  explicit MaskFlow(const MaskFlowOptions& options = {});

  /// `previous_gray` and `current_gray` (CV_8U, same size), `previous_mask` (CV_8U, that size,
  /// non-zero = target); `initial_px` is the displacement expected (DIS starts from it, since
  /// its coarse-to-fine pyramid on a small crop follows only a few pixels from zero). An empty
  /// mask, or too few samples, gives valid = false.
  MaskMotion Estimate(const cv::Mat& previous_gray, const cv::Mat& current_gray, const cv::Mat& previous_mask,
                      const Eigen::Vector2d& initial_px = Eigen::Vector2d::Zero()) const;

  const MaskFlowOptions& options() const { return options_; }

 private:
  MaskFlowOptions options_;
};

}  // namespace rrbench
