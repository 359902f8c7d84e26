#include "tracker/rrtrack/color_depth_segmenter.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "tracker/core/mask_statistics.h"

namespace rrbench {
namespace {

// Keeps unseen colours neutral (odds ~1) rather than certain either way.
constexpr float kHistogramFloor = 1e-5f;

float BinaryEntropy(float p) {
  return -(p * std::log2(p) + (1.0f - p) * std::log2(1.0f - p));
}

void Normalize(std::vector<float>& histogram) {
  double sum = 0.0;
  for (float v : histogram) sum += v;
  if (sum <= 0.0) return;
  for (float& v : histogram) v = static_cast<float>(v / sum);
}

void Blend(std::vector<float>& histogram, const std::vector<float>& fresh, double rate) {
  const float r = static_cast<float>(rate);
  for (size_t i = 0; i < histogram.size(); ++i) histogram[i] = (1.0f - r) * histogram[i] + r * fresh[i];
}

/// The histogram blurred by [1 2 1] / 4 along each colour axis (bins b * n^2 + g * n + r): a
/// kernel density, so that a shade one bin away from the ones seen (a face turned to the
/// light) keeps its side's likelihood instead of becoming an unseen, neutral colour.
std::vector<float> SmoothHistogram(const std::vector<float>& histogram, int bins_per_channel) {
  const int n = bins_per_channel;
  std::vector<float> a = histogram, b(histogram.size());
  for (const int stride : {1, n, n * n}) {
    for (int i = 0; i < static_cast<int>(a.size()); ++i) {
      const int coordinate = (i / stride) % n;
      const float left = coordinate > 0 ? a[i - stride] : a[i];
      const float right = coordinate < n - 1 ? a[i + stride] : a[i];
      b[i] = 0.25f * left + 0.5f * a[i] + 0.25f * right;
    }
    std::swap(a, b);
  }
  return a;
}

Eigen::Vector3d UnitOrZero(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return n > 0.0 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
}

/// Full-resolution coordinate of grid cell `i` along one axis (nearest pixel, clipped).
int GridToPixel(int origin, int i, double scale, int size) {
  const int p = static_cast<int>(std::floor(origin + (i + 0.5) / scale));
  return std::clamp(p, 0, size - 1);
}

/// Writes a grid mask (grid cell i covers full-resolution [origin + i / s, origin + (i + 1) / s))
/// into the full-resolution `mask` over `window`.
void UpsampleInto(const cv::Mat& grid, const cv::Rect& window, double scale, cv::Mat& mask) {
  std::vector<int> column(window.width);
  for (int x = 0; x < window.width; ++x) {
    column[x] = std::min(grid.cols - 1, static_cast<int>(std::floor((x + 0.5) * scale)));
  }
  for (int y = 0; y < window.height; ++y) {
    const int j = std::min(grid.rows - 1, static_cast<int>(std::floor((y + 0.5) * scale)));
    const uchar* g = grid.ptr<uchar>(j);
    uchar* m = mask.ptr<uchar>(window.y + y) + window.x;
    for (int x = 0; x < window.width; ++x) m[x] = g[column[x]];
  }
}

/// The grid Propagate classifies: the search window (the predicted render's crop grown by the
/// margin, clipped to the image) at a resolution that brings the object to about
/// target_size_px, with the predicted mask and depth sampled onto it.
struct PropagationGrid {
  cv::Rect window;  ///< full-resolution pixels; empty when the crop misses the image
  double scale = 1.0;  ///< grid cells per full-resolution pixel
  int width = 0, height = 0;
  std::vector<int> frame_x, frame_y;  ///< grid column / row -> frame pixel column / row
  cv::Mat prior_mask;       ///< CV_8U, 255 where the predicted mask covers the cell
  cv::Mat reference_depth;  ///< CV_32F, the predicted depth there, 0 elsewhere
  float prior_near = 1e30f, prior_far = 0.0f;  ///< the predicted depth's range; far 0 = none
};

PropagationGrid MakePropagationGrid(const cv::Rect& image, const MaskRender& predicted, int margin,
                                    const ColorDepthSegmenterOptions& options) {
  PropagationGrid grid;
  const double predicted_scale = predicted.scale;
  // Object size from the predicted mask's bounding box, in full-resolution pixels.
  const cv::Rect predicted_box = cv::boundingRect(predicted.mask);
  const double object_px = std::max(predicted_box.width, predicted_box.height) / predicted_scale;
  const cv::Rect crop = predicted.FullResolutionRoi();
  const cv::Rect window =
      cv::Rect(crop.x - margin, crop.y - margin, crop.width + 2 * margin, crop.height + 2 * margin) & image;
  grid.window = window;
  if (window.area() == 0) return grid;
  double scale = std::clamp(options.target_size_px / std::max(object_px, 1.0), options.min_scale,
                            options.max_scale);
  scale = std::min(scale, options.max_grid_px / static_cast<double>(std::max(window.width, window.height)));
  grid.scale = scale;
  const int grid_width = std::max(1, static_cast<int>(std::ceil(window.width * scale - 1e-9)));
  const int grid_height = std::max(1, static_cast<int>(std::ceil(window.height * scale - 1e-9)));
  grid.width = grid_width;
  grid.height = grid_height;

  // Grid cell -> frame pixel and -> cell of the predicted render.
  std::vector<int> predicted_x(grid_width), predicted_y(grid_height);
  grid.frame_x.resize(grid_width);
  grid.frame_y.resize(grid_height);
  auto predicted_cell = [&](int origin, int i, int roi_origin, int roi_size) {
    const double u = origin + (i + 0.5) / scale - 0.5;
    const int cell = static_cast<int>(std::floor((u + 0.5) * predicted_scale)) - roi_origin;
    return cell >= 0 && cell < roi_size ? cell : -1;
  };
  for (int i = 0; i < grid_width; ++i) {
    grid.frame_x[i] = GridToPixel(window.x, i, scale, image.width);
    predicted_x[i] = predicted_cell(window.x, i, predicted.roi_scaled.x, predicted.roi_scaled.width);
  }
  for (int j = 0; j < grid_height; ++j) {
    grid.frame_y[j] = GridToPixel(window.y, j, scale, image.height);
    predicted_y[j] = predicted_cell(window.y, j, predicted.roi_scaled.y, predicted.roi_scaled.height);
  }
  grid.prior_mask = cv::Mat(grid_height, grid_width, CV_8U, cv::Scalar(0));
  grid.reference_depth = cv::Mat(grid_height, grid_width, CV_32F, cv::Scalar(0.0f));
  for (int j = 0; j < grid_height; ++j) {
    if (predicted_y[j] < 0) continue;
    const uchar* pm = predicted.mask.ptr<uchar>(predicted_y[j]);
    const float* pd = predicted.depth.ptr<float>(predicted_y[j]);
    uchar* m = grid.prior_mask.ptr<uchar>(j);
    float* z = grid.reference_depth.ptr<float>(j);
    for (int i = 0; i < grid_width; ++i) {
      const int c = predicted_x[i];
      if (c < 0 || !pm[c]) continue;
      m[i] = 255;
      z[i] = pd[c];
      grid.prior_near = std::min(grid.prior_near, pd[c]);
      grid.prior_far = std::max(grid.prior_far, pd[c]);
    }
  }
  return grid;
}

/// Per grid cell: the flat-prior posterior (for H_t), the colour log-odds, and the foreground
/// decision of the full posterior (colour odds x depth likelihood x shape prior, 255 = object).
struct GridScores {
  cv::Mat observation;  ///< CV_32F
  cv::Mat log_odds;     ///< CV_32F
  cv::Mat foreground;   ///< CV_8U
};

GridScores ScoreGrid(const Frame& frame, const PropagationGrid& grid, int margin, const ColorHistograms& bins,
                     const std::vector<float>& colour_odds, const std::vector<float>& colour_log_odds,
                     const ColorDepthSegmenterOptions& options, double diameter) {
  const int grid_width = grid.width, grid_height = grid.height;
  // Signed distance to the predicted mask, grid px (positive outside).
  cv::Mat outside_distance, inside_distance, outside_mask;
  cv::bitwise_not(grid.prior_mask, outside_mask);
  cv::distanceTransform(outside_mask, outside_distance, cv::DIST_L2, cv::DIST_MASK_3);
  cv::distanceTransform(grid.prior_mask, inside_distance, cv::DIST_L2, cv::DIST_MASK_3);

  const float clamp_low = static_cast<float>(options.posterior_clamp), clamp_high = 1.0f - clamp_low;
  const float sigma = static_cast<float>(std::max(options.depth_sigma_min, options.depth_sigma_diameter * diameter));
  const float inverse_two_sigma2 = 1.0f / (2.0f * sigma * sigma);
  const float peak = static_cast<float>(options.depth_peak_ratio);
  const float floor_ratio = static_cast<float>(options.depth_floor_ratio);
  const float occluder = static_cast<float>(options.occluder_margin);
  const float amplitude = static_cast<float>(options.shape_amplitude);
  const float width = static_cast<float>(options.shape_width_px + options.shape_width_per_margin * margin * grid.scale);
  const float inverse_two_width = 1.0f / (2.0f * width);
  const bool has_depth = !frame.depth.empty();
  const float prior_near = grid.prior_near, prior_far = grid.prior_far;

  GridScores scores;
  scores.observation.create(grid_height, grid_width, CV_32F);
  scores.log_odds.create(grid_height, grid_width, CV_32F);
  scores.foreground.create(grid_height, grid_width, CV_8U);
  for (int j = 0; j < grid_height; ++j) {
    const cv::Vec3b* rgb = frame.rgb.ptr<cv::Vec3b>(grid.frame_y[j]);
    const float* depth = has_depth ? frame.depth.ptr<float>(grid.frame_y[j]) : nullptr;
    const float* z_ref = grid.reference_depth.ptr<float>(j);
    const float* outside = outside_distance.ptr<float>(j);
    const float* inside = inside_distance.ptr<float>(j);
    float* o_out = scores.observation.ptr<float>(j);
    float* l_out = scores.log_odds.ptr<float>(j);
    uchar* fg = scores.foreground.ptr<uchar>(j);
    for (int i = 0; i < grid_width; ++i) {
      const int x = grid.frame_x[i];
      const int bin = bins.Bin(rgb[x]);
      float ratio = colour_odds[bin];
      l_out[i] = colour_log_odds[bin];
      bool occluded = false;
      const float d = depth ? depth[x] : 0.0f;
      if (d > 0.0f) {
        // Where the prediction has depth, compare with it; elsewhere with its depth range.
        float offset;
        if (z_ref[i] > 0.0f) {
          offset = d - z_ref[i];
          occluded = offset < -occluder;
        } else {
          offset = d < prior_near ? d - prior_near : (d > prior_far ? d - prior_far : 0.0f);
          occluded = offset < -occluder;
        }
        ratio *= floor_ratio + (peak - floor_ratio) * std::exp(-offset * offset * inverse_two_sigma2);
      }
      const float sd = outside[i] > 0.0f ? outside[i] - 0.5f : 0.5f - inside[i];
      const float prior = 0.5f - amplitude * std::tanh(sd * inverse_two_width);
      const float odds = prior / (1.0f - prior) * ratio;
      const float p = std::clamp(odds / (1.0f + odds), clamp_low, clamp_high);
      o_out[i] = std::clamp(ratio / (1.0f + ratio), clamp_low, clamp_high);
      fg[i] = (!occluded && p > 0.5f) ? 255 : 0;
    }
  }
  return scores;
}

/// Keeps the foreground components that overlap the predicted mask (clears the others in
/// scores.foreground) and sums the binary entropy of the observation and the colour log-odds
/// over the kept cells; returns their count.
int KeepComponentsOnPrior(const cv::Mat& prior_mask, GridScores& scores, double* entropy_sum,
                          double* log_odds_sum) {
  cv::Mat labels;
  const int label_count = cv::connectedComponents(scores.foreground, labels, 8, CV_32S);
  std::vector<uchar> keep(label_count, 0);
  for (int j = 0; j < labels.rows; ++j) {
    const int* l = labels.ptr<int>(j);
    const uchar* m = prior_mask.ptr<uchar>(j);
    for (int i = 0; i < labels.cols; ++i) {
      if (m[i] && l[i] > 0) keep[l[i]] = 1;
    }
  }
  int kept = 0;
  for (int j = 0; j < labels.rows; ++j) {
    const int* l = labels.ptr<int>(j);
    uchar* fg = scores.foreground.ptr<uchar>(j);
    const float* o = scores.observation.ptr<float>(j);
    const float* lo = scores.log_odds.ptr<float>(j);
    for (int i = 0; i < labels.cols; ++i) {
      if (!keep[l[i]]) {
        fg[i] = 0;
        continue;
      }
      *entropy_sum += BinaryEntropy(o[i]);
      *log_odds_sum += lo[i];
      ++kept;
    }
  }
  return kept;
}

}  // namespace

void ColorDepthSegmenterOptions::Check(const std::string& source) const {
  if (!(target_size_px >= 4.0)) throw InputError(source, "target_size_px", "expected >= 4 grid pixels");
  if (!(min_scale > 0.0 && min_scale <= 1.0)) throw InputError(source, "min_scale", "expected a number in (0, 1]");
  if (!(max_scale >= min_scale && max_scale <= 1.0)) {
    throw InputError(source, "max_scale", "expected a number in [min_scale, 1]");
  }
  if (max_grid_px < 16) throw InputError(source, "max_grid_px", "expected >= 16");
  if (bins_per_channel < 2 || bins_per_channel > 64 || (bins_per_channel & (bins_per_channel - 1)) != 0) {
    throw InputError(source, "bins_per_channel", "expected a power of two in [2, 64]");
  }
  if (!(depth_sigma_min > 0.0)) throw InputError(source, "depth_sigma_min", "expected > 0 metres");
  if (!(depth_sigma_diameter >= 0.0)) throw InputError(source, "depth_sigma_diameter", "expected >= 0");
  if (!(depth_peak_ratio >= 1.0)) throw InputError(source, "depth_peak_ratio", "expected >= 1");
  if (!(depth_floor_ratio > 0.0 && depth_floor_ratio <= 1.0)) {
    throw InputError(source, "depth_floor_ratio", "expected a number in (0, 1]");
  }
  if (!(occluder_margin > 0.0)) throw InputError(source, "occluder_margin", "expected > 0 metres");
  if (!(shape_amplitude > 0.0 && shape_amplitude < 0.5)) {
    throw InputError(source, "shape_amplitude", "expected a number in (0, 0.5)");
  }
  if (!(shape_width_px > 0.0)) throw InputError(source, "shape_width_px", "expected > 0 grid pixels");
  if (!(shape_width_per_margin >= 0.0)) throw InputError(source, "shape_width_per_margin", "expected >= 0");
  if (!(posterior_clamp > 0.0 && posterior_clamp < 0.5)) {
    throw InputError(source, "posterior_clamp", "expected a number in (0, 0.5)");
  }
  if (!(short_term_rate > 0.0 && short_term_rate <= 1.0)) {
    throw InputError(source, "short_term_rate", "expected a number in (0, 1]");
  }
  if (!(short_term_weight >= 0.0 && short_term_weight <= 1.0)) {
    throw InputError(source, "short_term_weight", "expected a number in [0, 1]");
  }
  if (!(ring_fraction > 0.0)) throw InputError(source, "ring_fraction", "expected > 0");
  if (max_keyframes < 1) throw InputError(source, "max_keyframes", "expected >= 1");
  if (!(keyframe_merge_angle >= 0.0 && keyframe_merge_angle <= M_PI)) {
    throw InputError(source, "keyframe_merge_angle", "expected radians in [0, pi]");
  }
  if (!(keyframe_merge_rate > 0.0 && keyframe_merge_rate <= 1.0)) {
    throw InputError(source, "keyframe_merge_rate", "expected a number in (0, 1]");
  }
  if (!(global_background_rate >= 0.0 && global_background_rate <= 1.0)) {
    throw InputError(source, "global_background_rate", "expected a number in [0, 1]");
  }
  if (!(search_scale > 0.0 && search_scale <= 1.0)) {
    throw InputError(source, "search_scale", "expected a number in (0, 1]");
  }
  if (!(search_min_area_ratio > 0.0)) throw InputError(source, "search_min_area_ratio", "expected > 0");
  if (!(search_max_area_ratio > search_min_area_ratio)) {
    throw InputError(source, "search_max_area_ratio", "expected > search_min_area_ratio");
  }
  if (search_min_blob_px < 1) throw InputError(source, "search_min_blob_px", "expected >= 1");
}

nlohmann::json ColorDepthSegmenterOptions::ToJson() const {
  return {{"target_size_px", target_size_px},
          {"min_scale", min_scale},
          {"max_scale", max_scale},
          {"max_grid_px", max_grid_px},
          {"bins_per_channel", bins_per_channel},
          {"smooth_histograms", smooth_histograms},
          {"depth_sigma_min", depth_sigma_min},
          {"depth_sigma_diameter", depth_sigma_diameter},
          {"depth_peak_ratio", depth_peak_ratio},
          {"depth_floor_ratio", depth_floor_ratio},
          {"occluder_margin", occluder_margin},
          {"shape_amplitude", shape_amplitude},
          {"shape_width_px", shape_width_px},
          {"shape_width_per_margin", shape_width_per_margin},
          {"posterior_clamp", posterior_clamp},
          {"short_term_rate", short_term_rate},
          {"short_term_weight", short_term_weight},
          {"ring_fraction", ring_fraction},
          {"max_keyframes", max_keyframes},
          {"keyframe_merge_angle", keyframe_merge_angle},
          {"keyframe_merge_rate", keyframe_merge_rate},
          {"global_background_rate", global_background_rate},
          {"search_scale", search_scale},
          {"search_min_area_ratio", search_min_area_ratio},
          {"search_max_area_ratio", search_max_area_ratio},
          {"search_min_blob_px", search_min_blob_px}};
}

ColorDepthSegmenterOptions ColorDepthSegmenterOptions::FromJson(const nlohmann::json& json,
                                                                const std::string& source) {
  ColorDepthSegmenterOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("target_size_px", options.target_size_px);
  reader.Read("min_scale", options.min_scale);
  reader.Read("max_scale", options.max_scale);
  reader.Read("max_grid_px", options.max_grid_px);
  reader.Read("bins_per_channel", options.bins_per_channel);
  reader.Read("smooth_histograms", options.smooth_histograms);
  reader.Read("depth_sigma_min", options.depth_sigma_min);
  reader.Read("depth_sigma_diameter", options.depth_sigma_diameter);
  reader.Read("depth_peak_ratio", options.depth_peak_ratio);
  reader.Read("depth_floor_ratio", options.depth_floor_ratio);
  reader.Read("occluder_margin", options.occluder_margin);
  reader.Read("shape_amplitude", options.shape_amplitude);
  reader.Read("shape_width_px", options.shape_width_px);
  reader.Read("shape_width_per_margin", options.shape_width_per_margin);
  reader.Read("posterior_clamp", options.posterior_clamp);
  reader.Read("short_term_rate", options.short_term_rate);
  reader.Read("short_term_weight", options.short_term_weight);
  reader.Read("ring_fraction", options.ring_fraction);
  reader.Read("max_keyframes", options.max_keyframes);
  reader.Read("keyframe_merge_angle", options.keyframe_merge_angle);
  reader.Read("keyframe_merge_rate", options.keyframe_merge_rate);
  reader.Read("global_background_rate", options.global_background_rate);
  reader.Read("search_scale", options.search_scale);
  reader.Read("search_min_area_ratio", options.search_min_area_ratio);
  reader.Read("search_max_area_ratio", options.search_max_area_ratio);
  reader.Read("search_min_blob_px", options.search_min_blob_px);
  options.Check(source);
  return options;
}

ColorDepthSegmenter::ColorDepthSegmenter(const Frame& first_frame, const cv::Mat& visible_mask,
                                         const Eigen::Vector3d& view_in_obj, double diameter,
                                         const ColorDepthSegmenterOptions& options)
    : options_(options), diameter_(diameter), short_term_(options.bins_per_channel) {
  options_.Check();
  if (!(diameter > 0.0)) throw std::invalid_argument("ColorDepthSegmenter: diameter must be > 0");
  if (first_frame.rgb.type() != CV_8UC3 || visible_mask.type() != CV_8U ||
      visible_mask.size() != first_frame.rgb.size()) {
    throw std::invalid_argument("ColorDepthSegmenter: expected a CV_8UC3 frame and a CV_8U mask of its size");
  }
  const cv::Rect box = cv::boundingRect(visible_mask);
  if (box.area() == 0) throw std::invalid_argument("ColorDepthSegmenter: the first visible mask is empty");
  const int ring_px = std::max(4, static_cast<int>(options_.ring_fraction * std::max(box.width, box.height)));
  short_term_.InitializeFromMask(first_frame.rgb, visible_mask, ring_px);
  Keyframe keyframe;
  keyframe.view_in_obj = UnitOrZero(view_in_obj);
  keyframe.foreground = ForegroundHistogram(first_frame.rgb, visible_mask, cv::Mat());
  keyframe.last_used = ++clock_;
  keyframes_.push_back(std::move(keyframe));
  // The global background starts as the whole first frame but the target.
  global_background_.assign(short_term_.bin_count(), 0.0f);
  for (int y = 0; y < visible_mask.rows; y += 2) {
    const uchar* m = visible_mask.ptr<uchar>(y);
    const cv::Vec3b* c = first_frame.rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < visible_mask.cols; x += 2) {
      if (!m[x]) global_background_[short_term_.Bin(c[x])] += 1.0f;
    }
  }
  Normalize(global_background_);
}

std::vector<float> ColorDepthSegmenter::ForegroundHistogram(const cv::Mat& bgr, const cv::Mat& mask,
                                                            const cv::Mat& depth) const {
  const cv::Rect box = cv::boundingRect(mask);
  std::vector<float> histogram(short_term_.bin_count(), 0.0f);
  if (box.area() == 0) return histogram;
  // Occluders in front of a rendered mask: much nearer than the target's median depth.
  float nearest = 0.0f;
  const float median = MedianDepthInMask(depth, mask);
  if (median > 0.0f) nearest = median - static_cast<float>(0.5 * diameter_ + options_.occluder_margin);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    const float* d = depth.empty() ? nullptr : depth.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!m[x]) continue;
      if (d && d[x] > 0.0f && d[x] < nearest) continue;
      histogram[short_term_.Bin(c[x])] += 1.0f;
    }
  }
  Normalize(histogram);
  return histogram;
}

int ColorDepthSegmenter::NearestKeyframe(const Eigen::Vector3d& view_in_obj) const {
  const Eigen::Vector3d view = UnitOrZero(view_in_obj);
  int best = 0;
  double best_dot = -2.0;
  for (size_t i = 0; i < keyframes_.size(); ++i) {
    const double dot = keyframes_[i].view_in_obj.dot(view);
    if (dot > best_dot) best_dot = dot, best = static_cast<int>(i);
  }
  return best;
}

void ColorDepthSegmenter::UpdateGlobalBackground(const cv::Mat& bgr, const cv::Rect& excluded, double rate) {
  if (rate <= 0.0) return;
  constexpr int kStride = 4;
  std::vector<float> fresh(global_background_.size(), 0.0f);
  int count = 0;
  for (int y = kStride / 2; y < bgr.rows; y += kStride) {
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    const bool row_inside = y >= excluded.y && y < excluded.y + excluded.height;
    for (int x = kStride / 2; x < bgr.cols; x += kStride) {
      if (row_inside && x >= excluded.x && x < excluded.x + excluded.width) continue;
      fresh[short_term_.Bin(c[x])] += 1.0f;
      ++count;
    }
  }
  if (count == 0) return;
  Normalize(fresh);
  Blend(global_background_, fresh, rate);
}

Segmentation ColorDepthSegmenter::Propagate(const Frame& frame, const MaskRender& predicted,
                                            const Eigen::Vector3d& predicted_view_in_obj,
                                            double search_margin_px) {
  CV_Assert(frame.rgb.type() == CV_8UC3);
  Segmentation result;
  result.mask = cv::Mat::zeros(frame.rgb.size(), CV_8U);
  if (predicted.empty()) return result;
  const cv::Rect image(0, 0, frame.rgb.cols, frame.rgb.rows);
  const int margin = std::max(0, static_cast<int>(std::ceil(search_margin_px)));
  const PropagationGrid grid = MakePropagationGrid(image, predicted, margin, options_);
  result.roi = grid.window;
  if (grid.window.area() == 0) return result;
  if (grid.prior_far <= 0.0f) return result;  // the prediction does not reach the window's grid

  const int keyframe = NearestKeyframe(predicted_view_in_obj);
  keyframes_[keyframe].last_used = ++clock_;
  RefreshColourOdds(keyframe);
  GridScores scores = ScoreGrid(frame, grid, margin, short_term_, colour_odds_, colour_log_odds_, options_, diameter_);

  double entropy_sum = 0.0, log_odds_sum = 0.0;
  const int kept = KeepComponentsOnPrior(grid.prior_mask, scores, &entropy_sum, &log_odds_sum);
  if (kept == 0) return result;
  UpsampleInto(scores.foreground, grid.window, grid.scale, result.mask);
  result.area = cv::countNonZero(result.mask(grid.window));
  result.entropy = entropy_sum / kept;
  result.likelihood = log_odds_sum / kept;
  return result;
}

void ColorDepthSegmenter::RefreshColourOdds(int keyframe) {
  if (odds_version_ == memory_version_ && odds_keyframe_ == keyframe) return;
  const float clamp_low = static_cast<float>(options_.posterior_clamp), clamp_high = 1.0f - clamp_low;
  const float max_odds = clamp_high / clamp_low;
  const int bins = short_term_.bin_count();
  colour_odds_.resize(bins);
  colour_log_odds_.resize(bins);
  const float w = static_cast<float>(options_.short_term_weight);
  const std::vector<float>& key = keyframes_[keyframe].foreground;
  std::vector<float> foreground(bins), background(bins);
  for (int b = 0; b < bins; ++b) {
    foreground[b] = w * short_term_.foreground(b) + (1.0f - w) * key[b];
    background[b] = short_term_.background(b);
  }
  if (options_.smooth_histograms) {
    foreground = SmoothHistogram(foreground, options_.bins_per_channel);
    background = SmoothHistogram(background, options_.bins_per_channel);
  }
  for (int b = 0; b < bins; ++b) {
    const float f = foreground[b] + kHistogramFloor;
    const float g = background[b] + kHistogramFloor;
    colour_odds_[b] = std::clamp(f / g, 1.0f / max_odds, max_odds);
    colour_log_odds_[b] = std::log(colour_odds_[b]);
  }
  odds_version_ = memory_version_;
  odds_keyframe_ = keyframe;
}

std::vector<Segmentation> ColorDepthSegmenter::Search(const Frame& frame, int max_candidates) {
  CV_Assert(frame.rgb.type() == CV_8UC3);
  std::vector<Segmentation> candidates;
  if (max_candidates <= 0) return candidates;
  const cv::Rect image(0, 0, frame.rgb.cols, frame.rgb.rows);
  const double scale = options_.search_scale;
  const int grid_width = std::max(1, static_cast<int>(std::ceil(image.width * scale - 1e-9)));
  const int grid_height = std::max(1, static_cast<int>(std::ceil(image.height * scale - 1e-9)));

  const int bins = short_term_.bin_count();
  const float clamp_low = static_cast<float>(options_.posterior_clamp), clamp_high = 1.0f - clamp_low;
  const float max_odds = clamp_high / clamp_low;
  // Foreground: per bin the most target-like memory; background (scenery): the global one.
  std::vector<float> target(bins), scenery = global_background_;
  for (int b = 0; b < bins; ++b) {
    target[b] = short_term_.foreground(b);
    for (const Keyframe& k : keyframes_) target[b] = std::max(target[b], k.foreground[b]);
  }
  if (options_.smooth_histograms) {
    target = SmoothHistogram(target, options_.bins_per_channel);
    scenery = SmoothHistogram(scenery, options_.bins_per_channel);
  }
  std::vector<float> log_odds_of_bin(bins);
  for (int b = 0; b < bins; ++b) {
    const float odds = std::clamp((target[b] + kHistogramFloor) / (scenery[b] + kHistogramFloor),
                                  1.0f / max_odds, max_odds);
    log_odds_of_bin[b] = std::log(odds);
  }

  std::vector<int> frame_x(grid_width), frame_y(grid_height);
  for (int i = 0; i < grid_width; ++i) frame_x[i] = GridToPixel(0, i, scale, image.width);
  for (int j = 0; j < grid_height; ++j) frame_y[j] = GridToPixel(0, j, scale, image.height);
  cv::Mat log_odds(grid_height, grid_width, CV_32F), depth(grid_height, grid_width, CV_32F);
  cv::Mat foreground(grid_height, grid_width, CV_8U);
  for (int j = 0; j < grid_height; ++j) {
    const cv::Vec3b* rgb = frame.rgb.ptr<cv::Vec3b>(frame_y[j]);
    const float* d = frame.depth.empty() ? nullptr : frame.depth.ptr<float>(frame_y[j]);
    float* lo = log_odds.ptr<float>(j);
    float* z = depth.ptr<float>(j);
    uchar* fg = foreground.ptr<uchar>(j);
    for (int i = 0; i < grid_width; ++i) {
      lo[i] = log_odds_of_bin[short_term_.Bin(rgb[frame_x[i]])];
      z[i] = d ? d[frame_x[i]] : 0.0f;
      fg[i] = lo[i] >= 0.0f ? 255 : 0;
    }
  }
  // Closing joins the patches of a multi-coloured target before labelling.
  cv::morphologyEx(foreground, foreground, cv::MORPH_CLOSE, cv::Mat::ones(3, 3, CV_8U));
  cv::Mat labels, stats, centroids;
  const int label_count = cv::connectedComponentsWithStats(foreground, labels, stats, centroids, 8, CV_32S);

  struct Blob {
    int label;
    double likelihood;
    double entropy;
  };
  std::vector<Blob> blobs;
  const double focal = 0.5 * (frame.intrinsics.fx + frame.intrinsics.fy);
  std::vector<float> depths;
  // Hysteresis: colours no memory has seen are neutral (log odds 0), e.g. a face first seen now;
  // they join a blob only when it holds target-coloured pixels.
  std::vector<uchar> target_coloured(label_count, 0);
  for (int j = 0; j < grid_height; ++j) {
    const int* l = labels.ptr<int>(j);
    const float* lo = log_odds.ptr<float>(j);
    for (int i = 0; i < grid_width; ++i) {
      if (lo[i] > 0.0f) target_coloured[l[i]] = 1;
    }
  }
  for (int label = 1; label < label_count; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < options_.search_min_blob_px || !target_coloured[label]) continue;
    const cv::Rect box(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                       stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    depths.clear();
    double log_odds_sum = 0.0, entropy_sum = 0.0;
    for (int j = box.y; j < box.y + box.height; ++j) {
      const int* l = labels.ptr<int>(j);
      const float* lo = log_odds.ptr<float>(j);
      const float* z = depth.ptr<float>(j);
      for (int i = box.x; i < box.x + box.width; ++i) {
        if (l[i] != label) continue;
        log_odds_sum += lo[i];
        const float odds = std::exp(lo[i]);
        entropy_sum += BinaryEntropy(std::clamp(odds / (1.0f + odds), clamp_low, clamp_high));
        if (z[i] > 0.0f) depths.push_back(z[i]);
      }
    }
    if (!depths.empty() && focal > 0.0) {
      std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
      const double z = depths[depths.size() / 2];
      const double radius_px = focal * 0.5 * diameter_ / z;
      const double expected = M_PI * radius_px * radius_px;
      const double ratio = area / (scale * scale) / expected;
      if (ratio < options_.search_min_area_ratio || ratio > options_.search_max_area_ratio) continue;
    }
    blobs.push_back({label, log_odds_sum / area, entropy_sum / area});
  }
  std::stable_sort(blobs.begin(), blobs.end(),
                   [](const Blob& a, const Blob& b) { return a.likelihood > b.likelihood; });
  if (static_cast<int>(blobs.size()) > max_candidates) blobs.resize(max_candidates);
  for (const Blob& blob : blobs) {
    Segmentation candidate;
    cv::Mat grid_mask;
    cv::compare(labels, blob.label, grid_mask, cv::CMP_EQ);
    candidate.mask = cv::Mat::zeros(frame.rgb.size(), CV_8U);
    UpsampleInto(grid_mask, image, scale, candidate.mask);
    candidate.area = cv::countNonZero(candidate.mask);
    candidate.entropy = blob.entropy;
    candidate.likelihood = blob.likelihood;
    candidate.roi = cv::boundingRect(candidate.mask);
    candidates.push_back(std::move(candidate));
  }
  return candidates;
}

void ColorDepthSegmenter::WriteShortTerm(const Frame& frame, const Segmentation& observed) {
  if (observed.empty() || observed.mask.empty()) return;
  CV_Assert(observed.mask.type() == CV_8U && observed.mask.size() == frame.rgb.size());
  const cv::Rect box = cv::boundingRect(observed.mask);
  if (box.area() == 0) return;
  const int ring_px = std::max(4, static_cast<int>(options_.ring_fraction * std::max(box.width, box.height)));
  const cv::Rect ring =
      cv::Rect(box.x - ring_px, box.y - ring_px, box.width + 2 * ring_px, box.height + 2 * ring_px) &
      cv::Rect(0, 0, frame.rgb.cols, frame.rgb.rows);
  // A few thousand samples describe a histogram; a stride keeps large masks cheap.
  const int stride = std::max(1, static_cast<int>(std::sqrt(ring.area() / 8000.0)));
  std::vector<cv::Point> foreground, background;
  for (int y = ring.y; y < ring.y + ring.height; y += stride) {
    const uchar* m = observed.mask.ptr<uchar>(y);
    for (int x = ring.x; x < ring.x + ring.width; x += stride) {
      (m[x] ? foreground : background).emplace_back(x, y);
    }
  }
  short_term_.Update(frame.rgb, foreground, background, options_.short_term_rate);
  // Only a verified observation says where the target is not; learning the background from an
  // unverified Propagate would teach it the target's colours whenever the track is lost.
  UpdateGlobalBackground(frame.rgb, ring, options_.global_background_rate);
  ++memory_version_;
}

void ColorDepthSegmenter::WriteLongTerm(const Frame& frame, const cv::Mat& rendered_mask,
                                        const Eigen::Vector3d& view_in_obj) {
  CV_Assert(rendered_mask.type() == CV_8U && rendered_mask.size() == frame.rgb.size());
  std::vector<float> histogram = ForegroundHistogram(frame.rgb, rendered_mask, frame.depth);
  if (std::accumulate(histogram.begin(), histogram.end(), 0.0f) <= 0.0f) return;
  const Eigen::Vector3d view = UnitOrZero(view_in_obj);
  const int nearest = NearestKeyframe(view);
  const double angle = std::acos(std::clamp(keyframes_[nearest].view_in_obj.dot(view), -1.0, 1.0));
  if (angle <= options_.keyframe_merge_angle) {
    Blend(keyframes_[nearest].foreground, histogram, options_.keyframe_merge_rate);
    keyframes_[nearest].last_used = ++clock_;
  } else {
    if (static_cast<int>(keyframes_.size()) >= options_.max_keyframes) {
      const auto oldest = std::min_element(keyframes_.begin(), keyframes_.end(), [](const Keyframe& a, const Keyframe& b) {
        return a.last_used < b.last_used;
      });
      keyframes_.erase(oldest);
    }
    Keyframe keyframe;
    keyframe.view_in_obj = view;
    keyframe.foreground = std::move(histogram);
    keyframe.last_used = ++clock_;
    keyframes_.push_back(std::move(keyframe));
  }
  ++memory_version_;
}

}  // namespace rrbench
