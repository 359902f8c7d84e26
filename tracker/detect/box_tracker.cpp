#include "tracker/detect/box_tracker.h"

#include <algorithm>
#include <opencv2/tracking.hpp>
#include <stdexcept>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {

void BoxTrackerOptions::Check(const std::string& source) const {
  if (!(psr_threshold >= 0.0 && psr_threshold < 1.0)) throw InputError(source, "psr_threshold", "expected a number in [0, 1)");
  if (min_side_px < 2 || min_side_px > 256) throw InputError(source, "min_side_px", "expected an integer in [2, 256]");
}

nlohmann::json BoxTrackerOptions::ToJson() const {
  return {{"psr_threshold", psr_threshold}, {"min_side_px", min_side_px}};
}

BoxTrackerOptions BoxTrackerOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  BoxTrackerOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("psr_threshold", options.psr_threshold);
  reader.Read("min_side_px", options.min_side_px);
  options.Check(source);
  return options;
}

struct BoxTracker::Impl {
  cv::Ptr<cv::TrackerCSRT> tracker;
};

BoxTracker::BoxTracker(const BoxTrackerOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
}

BoxTracker::~BoxTracker() = default;
BoxTracker::BoxTracker(BoxTracker&&) noexcept = default;
BoxTracker& BoxTracker::operator=(BoxTracker&&) noexcept = default;

void BoxTracker::Init(const cv::Mat& bgr, const cv::Rect& box) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("BoxTracker::Init: expected a CV_8UC3 image");
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  cv::Rect clipped = box & image;
  if (clipped.empty()) throw std::invalid_argument("BoxTracker::Init: the box does not overlap the image");
  // Grown about its centre to the minimum side, then shifted back inside the image.
  const int width = std::min(bgr.cols, std::max(clipped.width, options_.min_side_px));
  const int height = std::min(bgr.rows, std::max(clipped.height, options_.min_side_px));
  const int x = std::clamp(clipped.x + clipped.width / 2 - width / 2, 0, bgr.cols - width);
  const int y = std::clamp(clipped.y + clipped.height / 2 - height / 2, 0, bgr.rows - height);
  clipped = cv::Rect(x, y, width, height);
  cv::TrackerCSRT::Params params;
  params.psr_threshold = static_cast<float>(options_.psr_threshold);
  impl_->tracker = cv::TrackerCSRT::create(params);
  impl_->tracker->init(bgr, clipped);
}

std::optional<cv::Rect> BoxTracker::Update(const cv::Mat& bgr) {
  if (!impl_->tracker) return std::nullopt;
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("BoxTracker::Update: expected a CV_8UC3 image");
  cv::Rect box;
  if (!impl_->tracker->update(bgr, box) || (box & cv::Rect(0, 0, bgr.cols, bgr.rows)).empty()) {
    impl_->tracker.reset();
    return std::nullopt;
  }
  return box;
}

bool BoxTracker::initialised() const { return static_cast<bool>(impl_->tracker); }

}  // namespace rrbench
