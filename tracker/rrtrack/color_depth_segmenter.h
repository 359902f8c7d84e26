#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/core/frame.h"
#include "tracker/refine/color_histograms.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/rrtrack/segmenter.h"

namespace rrbench {

/// Parameters of the ColorDepthSegmenter. Lengths in metres, angles in radians, "grid px" are
/// pixels of the working grid, "px" full-resolution pixels.
struct ColorDepthSegmenterOptions {
  // Working grid of Propagate.
  double target_size_px = 48.0;  ///< the predicted object's larger side on the grid, grid px
  double min_scale = 0.25;       ///< grid resolution relative to the camera, lower bound
  double max_scale = 1.0;        ///< ... upper bound (<= 1: never finer than the camera)
  int max_grid_px = 128;         ///< grid width and height cap (lowers the scale when exceeded)
  int bins_per_channel = 16;     ///< colour histogram bins per BGR channel (power of two)
  bool smooth_histograms = true; ///< read histograms blurred by one bin (shading changes)
  // Depth likelihood against the predicted render's depth z_ref.
  double depth_sigma_min = 0.01;       ///< foreground sigma is max(this, fraction * diameter)
  double depth_sigma_diameter = 0.15;  ///< ... fraction of the object diameter
  double depth_peak_ratio = 4.0;   ///< foreground/background depth likelihood ratio at d = z_ref
  double depth_floor_ratio = 0.05; ///< ... far from z_ref (the Gaussian sits on this floor)
  double occluder_margin = 0.03;   ///< pixels nearer than z_ref - this are occluders
  // Shape prior pi = 0.5 - amplitude tanh(sd / 2w) of the signed distance sd to the prediction.
  double shape_amplitude = 0.45;      ///< in (0, 0.5)
  double shape_width_px = 2.0;        ///< w at zero search margin, grid px
  double shape_width_per_margin = 0.25;  ///< w grows by this per grid px of search margin
  double posterior_clamp = 0.02;      ///< posteriors are clamped to [this, 1 - this]
  // Memory.
  double short_term_rate = 0.2;    ///< EMA rate of WriteShortTerm
  double short_term_weight = 0.5;  ///< h_f = weight h_short + (1 - weight) h_keyframe
  double ring_fraction = 0.5;      ///< background ring width as a fraction of the object size
  int max_keyframes = 32;          ///< long-term memory size (least recently used evicted)
  double keyframe_merge_angle = 0.349065850398866;  ///< 20 deg: merge a write into a keyframe this near
  double keyframe_merge_rate = 0.5;                 ///< EMA rate of a merge
  double global_background_rate = 0.05;  ///< EMA rate of Search's whole-frame background per WriteShortTerm
  // Search.
  double search_scale = 0.25;          ///< grid resolution of the whole-frame search
  double search_min_area_ratio = 0.2;  ///< blob area / expected projected area, lower bound
  double search_max_area_ratio = 3.0;  ///< ... upper bound
  int search_min_blob_px = 4;          ///< smaller blobs (grid px) are noise

  /// Throws InputError naming `source` and the offending field.
  void Check(const std::string& source = "color_depth_segmenter") const;
  nlohmann::json ToJson() const;
  /// Defaults overwritten by the members of `json`; unknown keys and bad values throw
  /// InputError naming `source` and the key.
  static ColorDepthSegmenterOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// The classical stand-in for RRTrack's CUTIE: a pixel-wise posterior segmenter (Bibby & Reid,
/// PWP3D) over colour histograms, a depth test against the predicted render and a smoothed-step
/// shape prior around the predicted silhouette, with a short-term memory (EMA histograms) and a
/// long-term memory of keyframe histograms filed by viewing direction.
///
/// Propagate works on a grid over the search window at a scale that makes the predicted object
/// target_size_px across. Per grid pixel the foreground posterior is
///   P = pi c r / (pi c r + 1 - pi), clamped to [posterior_clamp, 1 - posterior_clamp], with
/// - c = h_f / h_b, the colour odds: h_f = short_term_weight h_short + (1 - short_term_weight)
///   h_keyframe (the keyframe nearest to the predicted view), h_b the short-term local
///   background; both blurred by one bin, clamped like P;
/// - r = floor + (peak - floor) exp(-delta^2 / 2 sigma^2), the depth ratio: delta = d - z_ref
///   where the prediction has depth, else the distance of d to the prediction's depth range;
///   r = 1 where depth is missing. delta < -occluder_margin marks an occluder, never foreground;
/// - pi = 0.5 - shape_amplitude tanh(sd / 2w), the shape prior of the signed distance sd to the
///   predicted mask (grid px, positive outside).
/// M_t = {P > 0.5} minus occluders, keeping the connected components that overlap the
/// predicted mask. H_t is computed from the observation's posterior c r / (c r + 1), without
/// the shape prior, so that it says how much colour and depth support the mask rather than how
/// strong the prior is; `likelihood` is the mean log c (colour only, comparable with Search).
/// Deterministic and single-threaded.
class ColorDepthSegmenter : public Segmenter {
 public:
  /// Initialises the short-term memory, one keyframe (filed under `view_in_obj`, unit, object
  /// frame) and the global background from `first_frame` and the target's `visible_mask` in it
  /// (CV_8U, frame size, non-zero = target). `diameter` (metres, > 0) sets the depth sigma and
  /// the expected size of Search's blobs. Throws std::invalid_argument when the mask is empty or
  /// does not match the frame, InputError when the options are bad.
  ColorDepthSegmenter(const Frame& first_frame, const cv::Mat& visible_mask,
                      const Eigen::Vector3d& view_in_obj, double diameter,
                      const ColorDepthSegmenterOptions& options = {});

  /// See Segmenter::Propagate. Changes no memory but the recency of the keyframe it reads.
  Segmentation Propagate(const Frame& frame, const MaskRender& predicted,
                         const Eigen::Vector3d& predicted_view_in_obj,
                         double search_margin_px) override;
  /// See Segmenter::Search: the frame at search_scale with a flat prior, the foreground the
  /// per-bin maximum over the keyframes and the short-term memory, the background the global
  /// one; blobs holding target-coloured pixels (grown into colours no memory has seen), of
  /// plausible area for their median depth, ordered by `likelihood`; `roi` is the blob's box.
  std::vector<Segmentation> Search(const Frame& frame, int max_candidates) override;
  /// See Segmenter::WriteShortTerm: EMA (short_term_rate) of the foreground from the mask and of
  /// the background from a ring around its bounding box; the frame outside that ring is blended
  /// (global_background_rate) into Search's global background. An empty mask writes nothing.
  void WriteShortTerm(const Frame& frame, const Segmentation& observed) override;
  /// See Segmenter::WriteLongTerm: merged into the nearest keyframe within
  /// keyframe_merge_angle, else inserted (evicting the least recently used beyond
  /// max_keyframes). Pixels much nearer than the mask's median depth (occluders) are skipped.
  void WriteLongTerm(const Frame& frame, const cv::Mat& rendered_mask,
                     const Eigen::Vector3d& view_in_obj) override;

  /// Keyframes held by the long-term memory, in [1, max_keyframes].
  int keyframe_count() const { return static_cast<int>(keyframes_.size()); }
  const ColorDepthSegmenterOptions& options() const { return options_; }

 private:
  struct Keyframe {
    Eigen::Vector3d view_in_obj;
    std::vector<float> foreground;  // normalised
    int64_t last_used = 0;
  };

  int NearestKeyframe(const Eigen::Vector3d& view_in_obj) const;
  void UpdateGlobalBackground(const cv::Mat& bgr, const cv::Rect& excluded, double rate);
  std::vector<float> ForegroundHistogram(const cv::Mat& bgr, const cv::Mat& mask, const cv::Mat& depth) const;
  /// Recomputes colour_odds_ (h_f / h_b: short-term foreground blended with the keyframe's) when
  /// the memory or the keyframe changed since the last call.
  void RefreshColourOdds(int keyframe);

  ColorDepthSegmenterOptions options_;
  double diameter_;
  ColorHistograms short_term_;          // foreground and local background
  std::vector<Keyframe> keyframes_;
  std::vector<float> global_background_;  // normalised
  int64_t clock_ = 0;
  // Colour odds of Propagate, cached per keyframe and memory version.
  uint64_t memory_version_ = 0;
  uint64_t odds_version_ = ~uint64_t{0};
  int odds_keyframe_ = -1;
  std::vector<float> colour_odds_, colour_log_odds_;
};

}  // namespace rrbench
