#include "tracker/rrtrack/mask_flow.h"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

/// A smooth random texture (blurred noise), CV_8U, seeded.
cv::Mat Texture(const cv::Size& size, uint64_t seed) {
  cv::Mat noise(size, CV_8U);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 2.0);
  cv::normalize(smooth, smooth, 0, 255, cv::NORM_MINMAX);
  return smooth;
}

/// `image` with the square patch [x, x + side) x [y, y + side) of `patch` pasted at (x, y).
cv::Mat Paste(const cv::Mat& background, const cv::Mat& patch, int x, int y) {
  cv::Mat image = background.clone();
  patch.copyTo(image(cv::Rect(x, y, patch.cols, patch.rows)));
  return image;
}

}  // namespace

TEST_CASE("MaskFlow gives the displacement of the mask's pixels, not of the background", "[mask_flow]") {
  const cv::Size size(320, 240);
  const cv::Mat background = Texture(size, 1);
  const cv::Mat target = Texture(cv::Size(40, 40), 2);
  const MaskFlow flow;
  // A 40 px target moving (dx, dy) over a static background, as far as 20 px per frame, from an
  // expected displacement up to 6 px off (a constant-velocity prediction's error).
  const std::vector<std::pair<cv::Point, Eigen::Vector2d>> cases = {
      {cv::Point(6, -3), Eigen::Vector2d(0, 0)},
      {cv::Point(-12, 8), Eigen::Vector2d(-8, 4)},
      {cv::Point(20, 0), Eigen::Vector2d(14, 3)}};
  for (const auto& [shift, initial] : cases) {
    const cv::Mat previous = Paste(background, target, 140, 100);
    const cv::Mat current = Paste(background, target, 140 + shift.x, 100 + shift.y);
    cv::Mat mask(size, CV_8U, cv::Scalar(0));
    mask(cv::Rect(140, 100, 40, 40)).setTo(255);
    const MaskMotion motion = flow.Estimate(previous, current, mask, initial);
    INFO("shift " << shift << " estimated " << motion.displacement_px.transpose() << " spread " << motion.spread_px);
    REQUIRE(motion.valid);
    CHECK(motion.displacement_px.x() == Approx(shift.x).margin(1.0));
    CHECK(motion.displacement_px.y() == Approx(shift.y).margin(1.0));
    CHECK(motion.samples > 100);
  }
  // The same frames give the same bytes.
  const cv::Mat previous = Paste(background, target, 140, 100);
  const cv::Mat current = Paste(background, target, 146, 97);
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  mask(cv::Rect(140, 100, 40, 40)).setTo(255);
  const MaskMotion first = flow.Estimate(previous, current, mask), second = flow.Estimate(previous, current, mask);
  CHECK(first.displacement_px == second.displacement_px);
}

TEST_CASE("MaskFlow says when it has no displacement, and rejects bad input", "[mask_flow]") {
  const cv::Size size(160, 120);
  const cv::Mat image = Texture(size, 3);
  const MaskFlow flow;
  CHECK_FALSE(flow.Estimate(image, image, cv::Mat(size, CV_8U, cv::Scalar(0))).valid);  // empty mask
  cv::Mat speck(size, CV_8U, cv::Scalar(0));
  speck.at<uchar>(60, 80) = 255;  // one pixel: fewer than min_samples
  CHECK_FALSE(flow.Estimate(image, image, speck).valid);
  CHECK_THROWS_AS(flow.Estimate(image, cv::Mat(cv::Size(80, 60), CV_8U, cv::Scalar(0)), speck), std::invalid_argument);
  CHECK_THROWS_WITH(MaskFlowOptions::FromJson({{"preset", 3}}, "config.json"), Catch::Contains("preset"));
  CHECK_THROWS_WITH(MaskFlowOptions::FromJson({{"max_crop", 1}}, "config.json"), Catch::Contains("max_crop"));
  const MaskFlowOptions options = MaskFlowOptions::FromJson({{"max_crop_px", 96}}, "config.json");
  CHECK(MaskFlowOptions::FromJson(options.ToJson(), "round trip").ToJson() == options.ToJson());
}

}  // namespace rrbench
