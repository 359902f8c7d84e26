#include "tracker/core/mask_statistics.h"

#include <catch2/catch.hpp>

namespace rrbench {
namespace {

TEST_CASE("MaskBoxCentre is the bounding box's centre in pixel-centre coordinates", "[mask_statistics]") {
  cv::Mat mask(20, 30, CV_8U, cv::Scalar(0));
  mask(cv::Rect(4, 6, 10, 5)).setTo(255);  // pixels 4..13 x 6..10
  const Eigen::Vector2d centre = MaskBoxCentre(mask);
  CHECK(centre.x() == Approx(8.5));
  CHECK(centre.y() == Approx(8.0));
  CHECK(RectCentre(cv::Rect(0, 0, 1, 1)).isApprox(Eigen::Vector2d(0.0, 0.0)));
}

TEST_CASE("MedianDepthInMask takes valid depths under the mask only", "[mask_statistics]") {
  cv::Mat mask(10, 10, CV_8U, cv::Scalar(0));
  cv::Mat depth(10, 10, CV_32F, cv::Scalar(5.0f));  // outside the mask: ignored
  mask(cv::Rect(2, 2, 3, 1)).setTo(255);
  depth.at<float>(2, 2) = 1.0f;
  depth.at<float>(2, 3) = 0.0f;  // no measurement: ignored
  depth.at<float>(2, 4) = 3.0f;
  CHECK(MedianDepthInMask(depth, mask) == Approx(3.0f));  // the upper middle of {1, 3}
  depth.at<float>(2, 3) = 2.0f;
  CHECK(MedianDepthInMask(depth, mask) == Approx(2.0f));
  CHECK(MedianDepthInMask(cv::Mat(), mask) == 0.0f);
  CHECK(MedianDepthInMask(depth, cv::Mat(10, 10, CV_8U, cv::Scalar(0))) == 0.0f);
}

}  // namespace
}  // namespace rrbench
