#include "tracker/rrtrack/mask_flow.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <stdexcept>
#include <vector>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {
namespace {

double Median(std::vector<double>& values) {
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  double median = values[middle];
  if (values.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + middle));
  }
  return median;
}

}  // namespace

void MaskFlowOptions::Check(const std::string& source) const {
  if (!(margin_box_sizes >= 0.0)) throw InputError(source, "margin_box_sizes", "expected >= 0");
  if (!(min_margin_px >= 0.0)) throw InputError(source, "min_margin_px", "expected >= 0");
  if (max_crop_px < 16) throw InputError(source, "max_crop_px", "expected >= 16");
  if (preset < 0 || preset > 2) throw InputError(source, "preset", "expected 0 (ultrafast), 1 (fast) or 2 (medium)");
  if (finest_scale < 0 || finest_scale > 3) throw InputError(source, "finest_scale", "expected an integer in [0, 3]");
  if (min_samples < 1) throw InputError(source, "min_samples", "expected >= 1");
}

nlohmann::json MaskFlowOptions::ToJson() const {
  return {{"margin_box_sizes", margin_box_sizes},
          {"min_margin_px", min_margin_px},
          {"max_crop_px", max_crop_px},
          {"preset", preset},
          {"finest_scale", finest_scale},
          {"min_samples", min_samples}};
}

MaskFlowOptions MaskFlowOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  MaskFlowOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("margin_box_sizes", options.margin_box_sizes);
  reader.Read("min_margin_px", options.min_margin_px);
  reader.Read("max_crop_px", options.max_crop_px);
  reader.Read("preset", options.preset);
  reader.Read("finest_scale", options.finest_scale);
  reader.Read("min_samples", options.min_samples);
  options.Check(source);
  return options;
}

MaskFlow::MaskFlow(const MaskFlowOptions& options) : options_(options) { options_.Check(); }

MaskMotion MaskFlow::Estimate(const cv::Mat& previous_gray, const cv::Mat& current_gray,
                              const cv::Mat& previous_mask, const Eigen::Vector2d& initial_px) const {
  if (previous_gray.type() != CV_8U || current_gray.type() != CV_8U || previous_mask.type() != CV_8U ||
      previous_gray.size() != current_gray.size() || previous_mask.size() != previous_gray.size()) {
    throw std::invalid_argument("MaskFlow::Estimate: expected CV_8U images and mask of one size");
  }
  MaskMotion motion;
  const cv::Rect box = cv::boundingRect(previous_mask);
  if (box.area() == 0) return motion;
  const int margin = static_cast<int>(std::ceil(
      std::max(options_.min_margin_px, options_.margin_box_sizes * std::max(box.width, box.height))));
  const cv::Rect crop = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
                        cv::Rect(0, 0, previous_gray.cols, previous_gray.rows);
  const double scale = std::min(1.0, static_cast<double>(options_.max_crop_px) / std::max(crop.width, crop.height));
  const cv::Size grid(std::max(1, static_cast<int>(std::lround(crop.width * scale))),
                      std::max(1, static_cast<int>(std::lround(crop.height * scale))));
  cv::Mat previous_grid, current_grid, mask_grid;
  if (grid == crop.size()) {
    previous_grid = previous_gray(crop).clone();
    current_grid = current_gray(crop).clone();
    mask_grid = previous_mask(crop);
  } else {
    cv::resize(previous_gray(crop), previous_grid, grid, 0, 0, cv::INTER_AREA);
    cv::resize(current_gray(crop), current_grid, grid, 0, 0, cv::INTER_AREA);
    cv::resize(previous_mask(crop), mask_grid, grid, 0, 0, cv::INTER_NEAREST);
  }
  cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(options_.preset);
  dis->setFinestScale(options_.finest_scale);
  cv::Mat flow(grid, CV_32FC2, cv::Scalar(initial_px.x() * scale, initial_px.y() * scale));
  dis->calc(previous_grid, current_grid, flow);
  std::vector<double> xs, ys;
  for (int y = 0; y < grid.height; ++y) {
    const uchar* m = mask_grid.ptr<uchar>(y);
    const cv::Vec2f* f = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < grid.width; ++x) {
      if (m[x] == 0 || !std::isfinite(f[x][0]) || !std::isfinite(f[x][1])) continue;
      xs.push_back(f[x][0]);
      ys.push_back(f[x][1]);
    }
  }
  motion.samples = static_cast<int>(xs.size());
  if (motion.samples < options_.min_samples) return motion;
  std::vector<double> deviations_x = xs, deviations_y = ys;
  const double median_x = Median(xs), median_y = Median(ys);
  for (double& v : deviations_x) v = std::abs(v - median_x);
  for (double& v : deviations_y) v = std::abs(v - median_y);
  motion.displacement_px = Eigen::Vector2d(median_x, median_y) / scale;
  motion.spread_px = std::max(Median(deviations_x), Median(deviations_y)) / scale;
  motion.valid = true;
  return motion;
}

}  // namespace rrbench
