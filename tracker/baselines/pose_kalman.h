#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "dataset/core/rigid3.h"

namespace rrbench {

/// Noise of PoseKalman's constant-velocity model. Translations are in object diameters (so one
/// set of values serves a can and a drone), rotations in radians; all are standard deviations
/// per frame.
struct PoseKalmanOptions {
  double translation_acceleration = 0.05;  ///< process: change of the translation's velocity
  double rotation_acceleration = 0.05;     ///< process: change of the angular velocity
  double translation_measurement = 0.02;   ///< a refined pose's translation error
  double rotation_measurement = 0.03;      ///< a refined pose's rotation error

  /// Throws InputError naming `source` and the key for a value out of range.
  void Check(const std::string& source = "kalman") const;
  nlohmann::json ToJson() const;
  static PoseKalmanOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// A constant-velocity Kalman filter over a 6D pose (cv::KalmanFilter, 12 states: translation,
/// rotation and their velocities), as RGBTrack filters its poses. The rotation is a rotation
/// vector about a reference rotation that is moved onto each corrected estimate, so the state
/// stays small and away from the vector's wrap at pi.
class PoseKalman {
 public:
  /// Starts at `cam_from_obj` at rest; `diameter` (metres, > 0) scales the translation noise.
  PoseKalman(const Rigid3d& cam_from_obj, double diameter, const PoseKalmanOptions& options = {});
  ~PoseKalman();
  PoseKalman(PoseKalman&&) noexcept;
  PoseKalman& operator=(PoseKalman&&) noexcept;

  /// Advances one frame and returns the predicted pose.
  Rigid3d Predict();
  /// Fuses `measured` (a pose of the frame last predicted) and returns the filtered pose.
  Rigid3d Correct(const Rigid3d& measured);
  /// Restarts at `cam_from_obj` at rest (a re-initialisation).
  void Reset(const Rigid3d& cam_from_obj);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rrbench
