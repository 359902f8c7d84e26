#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/core/frame.h"
#include "dataset/core/rigid3.h"
#include "tracker/refine/color_histograms.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench {

/// Parameters of the PoseRefiner. The per-level vectors run coarse to fine and must have the
/// same length; defaults follow ICG's YCB-Video configuration (Stoiber et al. 2022) where it
/// has one, scaled to our resolutions.
struct PoseRefinerOptions {
  // Region modality: correspondence lines along the contour normals.
  bool use_region = true;
  std::vector<int> region_scales = {6, 3, 2};  ///< pixels per line segment, per level
  /// Standard deviation (pixels) added to each line's own uncertainty, per level.
  std::vector<double> region_sigmas = {8.0, 4.0, 4.0};
  int function_length = 8;       ///< segments of the smoothed-step window (ICG 8)
  int distribution_length = 12;  ///< candidate contour positions per line (ICG 12)
  double step_amplitude = 0.43;  ///< ICG's smoothed step: h_f(x) = 0.5 - a tanh(x / (2 s))
  double step_slope = 0.5;       ///< s, in segments
  double histogram_rate = 0.2;   ///< colour-model blending per UpdateAppearance
  /// Footprint-adapted lines: when the object's image diameter (from the initial pose) is below
  /// this many pixels, every level's scale is multiplied by diameter / this (rounded, at least
  /// 1 px), so a line spans the same share of a small object as of a large one. 0: fixed scales.
  /// Chosen on the dev preset (docs/tracker.md, "Footprint-adapted lines").
  double region_scale_reference_px = 100.0;

  // Depth modality: point-to-plane against observed depth.
  bool use_depth = true;
  /// Closest-point search window around the projected model point, metres, per level.
  std::vector<double> depth_windows = {0.05, 0.025, 0.01};
  double depth_stride = 0.005;  ///< search stride, metres (ICG 5 mm)
  /// Standard deviation of a point-to-plane residual, metres, per level.
  std::vector<double> depth_sigmas = {0.02, 0.005, 0.002};
  /// Tukey biweight cut-off as a multiple of the level's depth sigma.
  double tukey_factor = 4.0;
  /// An observation nearer than the model point by this much is an occluder (ICG 3 cm).
  double occlusion_threshold = 0.03;
  /// The sensor's depth noise at range: a standard deviation of this * z^2 (metres, z in
  /// metres; stereo: disparity sigma / (fx * baseline)). Each depth residual's sigma is
  /// hypot(the level's, this * z^2), and the occlusion margin and the closest-point window are
  /// at least 3 and 2 of them. 0: the fixed per-level values only. Chosen on the dev preset
  /// among 0, 0.002 and 0.004 (docs/tracker.md, "Depth noise at range").
  double depth_noise_quadratic = 0.002;
  /// How many of the finest levels associate each model point with the window's sample nearest
  /// to its projection in the image among those within the Tukey cut-off in depth (projective
  /// association), instead of the sample closest in 3D. Closest-point association picks, out of
  /// noisy depth, the sample that agrees with the current pose, so it barely pulls a pose that
  /// is off along the viewing ray by less than the noise spread; the projective sample does.
  /// 0: closest point on every level.
  int projective_depth_levels = 0;

  // Optimiser.
  int update_iterations = 2;  ///< Newton steps per correspondence iteration
  /// Extra correspondence iterations at the finest level until convergence.
  int max_final_iterations = 4;
  double tikhonov_rotation = 100.0;      ///< per rad^2 (ICG 1000 in its units)
  double tikhonov_translation = 3000.0;  ///< per m^2 (ICG 30000 in its units)
  /// Converged when a finest-level correspondence iteration moves the pose less than both
  /// of these, or changes the residuals (weighted RMS of J * step) by less than
  /// converged_translation (depth, metres) and converged_region_px (region, pixels).
  double converged_translation = 1e-4;  ///< metres
  double converged_rotation = 1e-3;     ///< radians
  double converged_region_px = 0.05;    ///< pixels
  /// A step larger than this is rejected (refinement stops, converged = false).
  double max_step_rotation = 0.8;  ///< radians (45 degrees)
  double max_step_diameters = 1.0; ///< in object diameters

  /// Throws InputError naming `source` for inconsistent or out-of-range parameters.
  void Check(const std::string& source = "refiner") const;
  nlohmann::json ToJson() const;
  /// Reads the keys present in `json` over the defaults; rejects unknown keys.
  static PoseRefinerOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// Which part of the refiner's coarse-to-fine schedule one Refine call runs. A refinement cut
/// short (a cap on the final iterations) can be finished later by a finest-only call with the
/// remaining iterations.
struct RefineSchedule {
  /// At most this many extra finest-level iterations, and never more than the options'
  /// max_final_iterations. Negative: the options' own.
  int max_final_iterations = -1;
  /// Starts at the finest level instead of the coarsest.
  bool finest_only = false;
};

/// What one refinement did.
struct RefineResult {
  Rigid3d cam_from_obj;          ///< refined pose (the initial pose when nothing could be used)
  bool converged = false;        ///< last finest-level step below the tolerances
  int iterations = 0;            ///< correspondence iterations used
  int view_index = -1;           ///< viewpoint-model view of the final pose
  /// The factor on every level's line scale (PoseRefinerOptions::region_scale_reference_px).
  double region_scale_factor = 1.0;
  int region_lines = 0;          ///< valid correspondence lines at the last iteration
  int depth_points = 0;          ///< depth correspondences at the last iteration
  double region_mean_offset_px = 0.0;  ///< mean |contour offset| of the last lines, pixels
  double depth_rms_m = 0.0;            ///< weighted RMS point-to-plane residual, metres
  double depth_inlier_fraction = 0.0;  ///< of model points in view with a valid observation
  std::map<std::string, double> stage_ms;  ///< "correspondence_region", "correspondence_depth", "solve"
  std::string failure;  ///< why converged = false, when it is known ("no data", "step too large")
};

/// Render-and-compare pose refinement on RGB-D with a sparse viewpoint model (ICG-style):
/// correspondence lines on colour posteriors along the model contour (the region term, which
/// keeps working without depth) and point-to-plane residuals against the observed depth with
/// a closest-point search around the projected model point, robust Tukey weights, coarse to
/// fine, Gauss-Newton with Tikhonov regularisation, poses updated in the object frame.
///
/// The refiner keeps the object's colour model; it must be initialised (InitializeAppearance)
/// for the region term to act. Single-threaded, not thread-safe.
class PoseRefiner {
 public:
  PoseRefiner(std::shared_ptr<const ViewpointModel> model, double diameter,
              const PoseRefinerOptions& options = {});

  /// Colour model from a frame and the object's visible mask (CV_8U, frame size).
  void InitializeAppearance(const Frame& frame, const cv::Mat& visible_mask);
  /// Blends in the colours on the inner and outer halves of the correspondence lines at
  /// `cam_from_obj` (the finest scale), skipping lines whose centre is occluded in depth.
  void UpdateAppearance(const Frame& frame, const Rigid3d& cam_from_obj);

  /// Refines `initial_cam_from_obj` (metres) against `frame`, over the part of the
  /// coarse-to-fine schedule that `schedule` names (by default the whole).
  RefineResult Refine(const Frame& frame, const Rigid3d& initial_cam_from_obj,
                      const RefineSchedule& schedule = {}) const;

  const PoseRefinerOptions& options() const { return options_; }
  const ColorHistograms& histograms() const { return histograms_; }
  const ViewpointModel& model() const { return *model_; }

 private:
  std::shared_ptr<const ViewpointModel> model_;
  double diameter_;
  PoseRefinerOptions options_;
  ColorHistograms histograms_;
};

/// The unit direction from the object centre to the camera, object frame (ICG's view lookup).
Eigen::Vector3d ViewDirectionInObj(const Rigid3d& cam_from_obj, const Eigen::Vector3d& center_in_obj);

}  // namespace rrbench
