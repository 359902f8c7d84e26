#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "tracker/core/tracker.h"

namespace custom {

/// Options of DepthCentroidTracker.
struct DepthCentroidOptions {
  double search_radius = 0.6;  ///< depth points within this share of the diameter of the predicted centre count
  double lost_below = 0.2;     ///< lost when fewer than this share of the first frame's points are found
  /// Unknown keys are refused (InputError naming `source`), as rrbench's own trackers do.
  static DepthCentroidOptions FromJson(const nlohmann::json& options, const std::string& source);
  nlohmann::json ToJson() const;
};

/// A small tracker against rrbench's Tracker interface: it keeps the first frame's rotation and
/// moves the object with the centroid of the depth points near its constant-velocity prediction.
/// Cheap and blind to rotation, so it shows how a user's tracker runs and scores in rrbench, not
/// a method to beat.
class DepthCentroidTracker : public rrbench::Tracker {
 public:
  DepthCentroidTracker(const rrbench::ObjectModel& object, const rrbench::TrackerInit& init,
                       const DepthCentroidOptions& options);
  std::string name() const override { return "depth_centroid"; }
  rrbench::TrackResult Track(const rrbench::Frame& frame) override;

 private:
  DepthCentroidOptions options_;
  double diameter_ = 0.0;
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_, velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre_from_surface_;  ///< object origin minus the visible surface centroid, camera frame
  int first_points_ = 0;
};

}  // namespace custom
