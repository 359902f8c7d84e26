#pragma once

// Small statistics of an observed mask that the segmenter, the descriptor and RRTrack's snap
// and recovery share, so that they agree on them.

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rrbench {

/// The centre of a rectangle in image coordinates (pixel centres at integers).
Eigen::Vector2d RectCentre(const cv::Rect& box);

/// The centre of a mask's (CV_8U, non-zero = set) bounding box, the paper's c(M_t): the point
/// the descriptor crops about and recovery places the object on.
Eigen::Vector2d MaskBoxCentre(const cv::Mat& mask);

/// The median of the valid depths (CV_32F metres, > 0) under a mask of the same size; 0 when
/// there is none or `depth` is empty.
float MedianDepthInMask(const cv::Mat& depth, const cv::Mat& mask);

}  // namespace rrbench
