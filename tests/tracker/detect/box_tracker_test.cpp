#include "tracker/detect/box_tracker.h"

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

/// A grey, lightly noisy image with a textured patch at `top_left`.
cv::Mat PatchImage(const cv::Point& top_left, uint64_t seed) {
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(110, 110, 110));
  Rng rng(seed);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const int noise = static_cast<int>(rng.Uniform(-6.0, 6.0));
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(110 + noise, 110 + noise, 110 + noise);
    }
  }
  // The same random 5 x 5 px blocks of two colours each frame (seed 99).
  Rng texture(99);
  for (int by = 0; by < 6; ++by) {
    for (int bx = 0; bx < 6; ++bx) {
      const cv::Vec3b colour = texture.Uniform(0.0, 1.0) < 0.5 ? cv::Vec3b(20, 60, 230) : cv::Vec3b(230, 200, 30);
      image(cv::Rect(top_left.x + 5 * bx, top_left.y + 5 * by, 5, 5)).setTo(cv::Scalar(colour[0], colour[1], colour[2]));
    }
  }
  return image;
}

TEST_CASE("BoxTracker follows a moving patch", "[detect]") {
  {
    BoxTracker tracker;
    CHECK_FALSE(tracker.initialised());
    CHECK_FALSE(tracker.Update(PatchImage({50, 60}, 0)).has_value());
    cv::Point at(50, 60);
    tracker.Init(PatchImage(at, 0), cv::Rect(at.x, at.y, 30, 30));
    CHECK(tracker.initialised());
    for (int i = 1; i <= 15; ++i) {
      at += cv::Point(4, 2);
      const std::optional<cv::Rect> box = tracker.Update(PatchImage(at, i));
      INFO("frame " << i);
      REQUIRE(box.has_value());
      CHECK(std::abs(box->x + 0.5 * box->width - (at.x + 15)) <= 1.5);
      CHECK(std::abs(box->y + 0.5 * box->height - (at.y + 15)) <= 1.5);
    }
  }
}

TEST_CASE("BoxTracker checks its input", "[detect]") {
  BoxTracker tracker;
  CHECK_THROWS_AS(tracker.Init(cv::Mat(10, 10, CV_8U), cv::Rect(0, 0, 5, 5)), std::invalid_argument);
  CHECK_THROWS_AS(tracker.Init(PatchImage({0, 0}, 0), cv::Rect(400, 300, 5, 5)), std::invalid_argument);
  // A tiny box is grown to min_side_px inside the image.
  tracker.Init(PatchImage({0, 0}, 0), cv::Rect(0, 0, 2, 2));
  CHECK(tracker.initialised());
  CHECK_THROWS_AS(BoxTrackerOptions::FromJson({{"type", "kcf"}}, "config.json"), InputError);
  CHECK_THROWS_AS(BoxTrackerOptions::FromJson({{"min_side_px", 1}}, "config.json"), InputError);
  BoxTrackerOptions options;
  options.psr_threshold = 0.05;
  CHECK(BoxTrackerOptions::FromJson(options.ToJson(), "round trip").ToJson() == options.ToJson());
}

}  // namespace
}  // namespace rrbench
