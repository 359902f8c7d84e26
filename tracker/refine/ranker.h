#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "dataset/core/frame.h"
#include "tracker/refine/color_histograms.h"
#include "tracker/refine/mask_renderer.h"

namespace rrbench {

/// Parameters of the Ranker: a logistic score of four cues (classical-substitutes.md §3.4).
/// The weights are the note's defaults, not yet fitted on generated data.
struct RankerOptions {
  double inlier_fraction_of_diameter = 0.1;  ///< |D_obs - D_r| below this * diameter is an inlier
  double occlusion_delta = 0.015;  ///< observed nearer than rendered by this: occluded (VSD delta)
  /// The silhouette and colour cues count only the rendered pixels the depth does not show to
  /// be occluded (observed nearer by occlusion_delta), when at least min_visible_share of the
  /// rendered pixels are visible so; otherwise, and when false, every rendered pixel.
  bool occlusion_aware = false;
  double min_visible_share = 0.3;
  /// The logistic weights fitted on the dev preset's logged recovery hypotheses (`rrbench fit
  /// ranker`, 2026-12-16; ROC AUC 0.927 on dev, 0.934 on full, against 0.782 / 0.784 for the
  /// hand-set -4, 3, -4, 3, 1 kept in configs/rrtrack_hand_ranker.json). The score estimates the
  /// probability that a hypothesis is within 0.1 d ADD-S; RRTrack's acceptance bounds it.
  double bias = -7.436724662780762;
  double weight_inliers = 2.6659958362579346;
  double weight_free_space = 1.1709527969360352;
  double weight_silhouette = 2.83817195892334;
  double weight_color = 6.314194679260254;
  void Check(const std::string& source = "ranker") const;
  nlohmann::json ToJson() const;
  static RankerOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// The cues and the score of one hypothesis.
struct RankScore {
  double depth_inliers = 0.0;  ///< V: share of unoccluded rendered pixels with depth within tau
  double free_space = 0.0;     ///< F: share where the sensor sees behind the rendered surface
  double silhouette = 0.0;     ///< I: IoU of the rendered mask and the observed/colour mask
  double color = 0.0;          ///< L: mean P(fg) inside the silhouette minus outside, in [-1, 1]
  double score = 0.0;          ///< sigmoid(bias + weights . cues), in (0, 1)
  int compared_pixels = 0;     ///< rendered pixels with a depth measurement, not occluded
  double visible_share = 1.0;  ///< rendered pixels not shown occluded by the depth, of all rendered
};

/// Scores a refined hypothesis against a frame (stands in for FoundationPose's ranker).
class Ranker {
 public:
  Ranker(double diameter, const RankerOptions& options = {});

  /// `render` is the hypothesis' silhouette (MaskRenderer); `observed_mask` (optional, CV_8U,
  /// frame size) is a segmentation to compare with; without it, the colour posterior > 0.5
  /// within the crop stands in. An empty render scores 0 on every cue.
  RankScore Score(const Frame& frame, const MaskRender& render, const ColorHistograms& histograms,
                  const cv::Mat& observed_mask = cv::Mat()) const;

 private:
  double diameter_;
  RankerOptions options_;
};

/// The ranker's score of `features` (depth_inliers, free_space, silhouette, color, as RankScore
/// holds them) under `options`: the sigmoid of bias + weights . cues. Ranker::Score and the fitter
/// both use it.
double RankerScore(const RankerOptions& options, const std::array<double, 4>& features);

}  // namespace rrbench
