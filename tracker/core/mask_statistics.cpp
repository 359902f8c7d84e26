#include "tracker/core/mask_statistics.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace rrbench {

Eigen::Vector2d RectCentre(const cv::Rect& box) {
  return {box.x + 0.5 * (box.width - 1), box.y + 0.5 * (box.height - 1)};
}

Eigen::Vector2d MaskBoxCentre(const cv::Mat& mask) { return RectCentre(cv::boundingRect(mask)); }

float MedianDepthInMask(const cv::Mat& depth, const cv::Mat& mask) {
  if (depth.empty()) return 0.0f;
  const cv::Rect box = cv::boundingRect(mask);
  std::vector<float> values;
  values.reserve(static_cast<size_t>(box.area()));
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    const float* d = depth.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (m[x] && d[x] > 0.0f) values.push_back(d[x]);
    }
  }
  if (values.empty()) return 0.0f;
  const auto middle = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace rrbench
