#pragma once

#include <opencv2/core.hpp>

#include "dataset/core/intrinsics.h"

namespace rrbench {

/// What a camera gives a tracker at one instant: the images and the intrinsics, nothing of the
/// ground truth.
struct Frame {
  int image_id = 0;
  double timestamp_s = 0.0;
  cv::Mat rgb;    ///< CV_8UC3, BGR
  cv::Mat depth;  ///< CV_32F, metres, 0 where there is no measurement
  Intrinsics intrinsics;
};

}  // namespace rrbench
