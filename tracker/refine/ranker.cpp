#include "tracker/refine/ranker.h"

#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {

void RankerOptions::Check(const std::string& source) const {
  if (!(inlier_fraction_of_diameter > 0.0)) {
    throw InputError(source, "inlier_fraction_of_diameter", "expected > 0");
  }
  if (!(occlusion_delta > 0.0)) throw InputError(source, "occlusion_delta", "expected > 0 metres");
  if (!(min_visible_share >= 0.0 && min_visible_share <= 1.0)) {
    throw InputError(source, "min_visible_share", "expected a share in [0, 1]");
  }
  for (double w : {bias, weight_inliers, weight_free_space, weight_silhouette, weight_color}) {
    if (!std::isfinite(w)) throw InputError(source, "weights", "expected finite numbers");
  }
}

nlohmann::json RankerOptions::ToJson() const {
  return {{"inlier_fraction_of_diameter", inlier_fraction_of_diameter},
          {"occlusion_delta", occlusion_delta},
          {"occlusion_aware", occlusion_aware},
          {"min_visible_share", min_visible_share},
          {"bias", bias},
          {"weight_inliers", weight_inliers},
          {"weight_free_space", weight_free_space},
          {"weight_silhouette", weight_silhouette},
          {"weight_color", weight_color}};
}

RankerOptions RankerOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  const JsonReader reader(json, source);
  reader.ExpectObject();
  RankerOptions options;
  const nlohmann::json defaults = options.ToJson();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("inlier_fraction_of_diameter", options.inlier_fraction_of_diameter);
  reader.Read("occlusion_delta", options.occlusion_delta);
  reader.Read("occlusion_aware", options.occlusion_aware);
  reader.Read("min_visible_share", options.min_visible_share);
  reader.Read("bias", options.bias);
  reader.Read("weight_inliers", options.weight_inliers);
  reader.Read("weight_free_space", options.weight_free_space);
  reader.Read("weight_silhouette", options.weight_silhouette);
  reader.Read("weight_color", options.weight_color);
  options.Check(source);
  return options;
}

Ranker::Ranker(double diameter, const RankerOptions& options) : diameter_(diameter), options_(options) {
  options_.Check();
}

RankScore Ranker::Score(const Frame& frame, const MaskRender& render,
                        const ColorHistograms& histograms, const cv::Mat& observed_mask) const {
  RankScore score;
  if (render.empty()) {
    score.score = 1.0 / (1.0 + std::exp(-options_.bias));
    return score;
  }
  const double tau = options_.inlier_fraction_of_diameter * diameter_;
  const double s = render.scale;
  int inliers = 0, behind = 0, compared = 0;
  // Silhouette and colour sums over every pixel of the crop, and the share of them that falls on
  // rendered pixels the depth shows occluded (the occlusion-aware cues leave those out).
  int rendered = 0, outside = 0, observed = 0, both = 0;
  double color_inside = 0.0, color_outside = 0.0;
  int occluded = 0, occluded_observed = 0;
  double occluded_color = 0.0;
  for (int j = 0; j < render.mask.rows; ++j) {
    const int y = static_cast<int>(std::floor((render.roi_scaled.y + j + 0.5) / s));
    if (y < 0 || y >= frame.intrinsics.height) continue;
    for (int i = 0; i < render.mask.cols; ++i) {
      const int x = static_cast<int>(std::floor((render.roi_scaled.x + i + 0.5) / s));
      if (x < 0 || x >= frame.intrinsics.width) continue;
      const bool in_render = render.mask.at<uchar>(j, i) != 0;
      const double pf = histograms.initialized()
                            ? histograms.ForegroundPosterior(frame.rgb.at<cv::Vec3b>(y, x))
                            : 0.5;
      const bool in_observed =
          observed_mask.empty() ? pf > 0.5 : observed_mask.at<uchar>(y, x) != 0;
      observed += in_observed;
      if (!in_render) {
        ++outside;
        color_outside += pf;
        continue;
      }
      ++rendered;
      color_inside += pf;
      both += in_observed;
      const float rendered_depth = render.depth.at<float>(j, i);
      const float measured = frame.depth.empty() ? 0.0f : frame.depth.at<float>(y, x);
      if (measured > 0.0f && measured < rendered_depth - options_.occlusion_delta) {
        ++occluded;
        occluded_observed += in_observed;
        occluded_color += pf;
      } else if (measured > 0.0f) {
        ++compared;
        if (std::abs(measured - rendered_depth) < tau) ++inliers;
        if (measured > rendered_depth + std::max(options_.occlusion_delta, tau)) ++behind;
      }
    }
  }
  score.compared_pixels = compared;
  score.depth_inliers = compared > 0 ? double(inliers) / compared : 0.0;
  score.free_space = compared > 0 ? double(behind) / compared : 0.0;
  score.visible_share = rendered > 0 ? double(rendered - occluded) / rendered : 0.0;
  if (options_.occlusion_aware && score.visible_share >= options_.min_visible_share) {
    rendered -= occluded;
    observed -= occluded_observed;
    both -= occluded_observed;
    color_inside -= occluded_color;
  }
  const int either = rendered + observed - both;
  score.silhouette = either > 0 ? double(both) / either : 0.0;
  score.color = (rendered > 0 ? color_inside / rendered : 0.0) - (outside > 0 ? color_outside / outside : 0.0);
  score.score = RankerScore(options_, {score.depth_inliers, score.free_space, score.silhouette, score.color});
  return score;
}

double RankerScore(const RankerOptions& options, const std::array<double, 4>& f) {
  const double logit = options.bias + options.weight_inliers * f[0] + options.weight_free_space * f[1] +
                       options.weight_silhouette * f[2] + options.weight_color * f[3];
  return 1.0 / (1.0 + std::exp(-logit));
}

}  // namespace rrbench
