#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "dataset/core/intrinsics.h"
#include "dataset/render/renderer.h"

namespace rrbench {

/// A time-of-flight depth camera (docs/rendering.md gives the sources of the defaults).
/// All lengths in metres, angles in degrees, probabilities in [0, 1].
struct TofParameters {
  /// Axial noise: sigma(z) = axial_sigma_base + axial_sigma_quadratic * (z - axial_reference)^2
  /// (the form of Nguyen et al. 2012, with their Kinect coefficients as defaults).
  double axial_sigma_base = 0.0012;
  double axial_sigma_quadratic = 0.0019;  ///< metres per square metre
  double axial_reference = 0.4;
  /// A pixel is at a depth edge when a 4-neighbour differs by more than this or has no depth.
  double edge_threshold = 0.02;
  /// At edges the depth is read from a neighbour offset by round(N(0, lateral_sigma_px)) in x, y.
  double lateral_sigma_px = 0.8;
  double edge_dropout_probability = 0.3;     ///< at edges: no measurement
  double flying_pixel_probability = 0.15;    ///< at edges: a depth between the two sides
  double grazing_angle_deg = 75.0;           ///< beyond this incidence angle ...
  double grazing_dropout_probability = 0.9;  ///< ... a pixel is lost with this probability
  double random_dropout_probability = 0.002; ///< anywhere
  double quantization = 0.001;               ///< output step (millimetres)
  double min_range = 0.2;
  double max_range = 6.0;
};

/// A rectified stereo pair whose left camera is the rendered one; the right camera sits at
/// +baseline along x. Disparity d = fx * baseline / z in pixels.
struct StereoParameters {
  double baseline = 0.05;              ///< metres
  double disparity_sigma_px = 0.1;     ///< Gaussian disparity noise
  double subpixel_step_px = 0.125;     ///< disparity quantisation (1/8 px, SGBM's 1/16 is finer)
  /// Textureless holes: grey-level standard deviation (0..1) in a window of
  /// texture_window_px below this gives no match.
  double min_texture_std = 0.01;
  int texture_window_px = 7;
  double min_disparity_px = 1.0;       ///< farther than fx * baseline / this: no depth
  double max_disparity_px = 160.0;     ///< nearer than fx * baseline / this: no depth
  bool occlusion_holes = true;         ///< pixels hidden from the right camera get no depth
};

/// The colour camera. Intensities are linear in [0, 1] before 8-bit quantisation.
struct RgbParameters {
  /// Shot noise: variance shot_noise_gain * intensity (a Poisson count seen through the gain).
  double shot_noise_gain = 0.0;
  double read_noise_sigma = 0.0;  ///< Gaussian read noise, intensity units
  double exposure_s = 0.0;        ///< exposure time; > 0 with motion_blur_samples > 1 blurs
  int motion_blur_samples = 1;    ///< sub-frame time samples over the exposure
  /// Rolling shutter: row r is exposed rolling_shutter_row_s * (r - (height - 1) / 2) seconds
  /// after the frame time; 0 = global shutter. Rendered in rolling_shutter_bands bands of rows.
  double rolling_shutter_row_s = 0.0;
  int rolling_shutter_bands = 16;
};

/// A sensor: which depth model, and the colour camera. Built in code or from JSON (FromJson
/// rejects unknown keys and types and lists the known ones), recorded in benchmark.json.
struct SensorModel {
  enum class Kind { kPerfect, kTof, kStereo };
  Kind kind = Kind::kPerfect;
  TofParameters tof;
  StereoParameters stereo;
  RgbParameters rgb;

  /// "perfect", "tof" or "stereo".
  std::string name() const;
  /// Throws InputError naming `source` for parameters out of range.
  void Check(const std::string& source = "sensor") const;
  /// {"type": name, "rgb": {...}, "<type>": {...}} with every parameter.
  nlohmann::json ToJson() const;
  static SensorModel FromJson(const nlohmann::json& json, const std::string& source = "sensor");
};

/// The measured depth (CV_32F, metres, 0 = no measurement) for a render's perfect depth,
/// incidence and (stereo) colour; the same seed gives the same bytes, on any thread count.
cv::Mat SimulateDepth(const SensorModel& sensor, const RenderOutput& render,
                      const Intrinsics& intrinsics, uint64_t seed);

/// The 8-bit BGR image for linear RGB `rgb` (CV_32FC3, RGB order) with shot and read noise,
/// clamped to [0, 1] and rounded to 8 bits. Seeded as SimulateDepth.
cv::Mat SimulateRgb(const RgbParameters& parameters, const cv::Mat& rgb, uint64_t seed);

}  // namespace rrbench
