#include "depth_centroid_tracker.h"

#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"

namespace custom {
namespace {

/// Depth points (camera frame, metres) within `radius` of `centre`, searched in the box the
/// sphere projects to, and optionally only where `mask` is set.
std::vector<Eigen::Vector3d> PointsNear(const rrbench::Frame& frame, const Eigen::Vector3d& centre, double radius,
                                        const cv::Mat& mask = cv::Mat()) {
  std::vector<Eigen::Vector3d> points;
  if (centre.z() <= radius) return points;
  const rrbench::Intrinsics& camera = frame.intrinsics;
  const Eigen::Vector2d pixel = camera.Project(centre);
  const double reach = camera.fx * radius / (centre.z() - radius);
  const int x0 = std::max(0, static_cast<int>(pixel.x() - reach)), x1 = std::min(frame.depth.cols - 1, static_cast<int>(pixel.x() + reach));
  const int y0 = std::max(0, static_cast<int>(pixel.y() - reach)), y1 = std::min(frame.depth.rows - 1, static_cast<int>(pixel.y() + reach));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (!mask.empty() && mask.at<uint8_t>(y, x) == 0) continue;
      const float depth = frame.depth.at<float>(y, x);
      if (depth <= 0.0f) continue;
      const Eigen::Vector3d point = camera.BackProject({x, y}, depth);
      if ((point - centre).norm() <= radius) points.push_back(point);
    }
  }
  return points;
}

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& point : points) sum += point;
  return sum / static_cast<double>(std::max<size_t>(points.size(), 1));
}

}  // namespace

DepthCentroidOptions DepthCentroidOptions::FromJson(const nlohmann::json& options, const std::string& source) {
  DepthCentroidOptions result;
  for (const auto& [key, value] : options.items()) {
    if (key == "search_radius" && value.is_number() && value.get<double>() > 0) {
      result.search_radius = value.get<double>();
    } else if (key == "lost_below" && value.is_number() && value.get<double>() >= 0 && value.get<double>() < 1) {
      result.lost_below = value.get<double>();
    } else {
      throw rrbench::InputError(source, key, "search_radius (> 0) or lost_below (in [0, 1))");
    }
  }
  return result;
}

nlohmann::json DepthCentroidOptions::ToJson() const {
  return {{"search_radius", search_radius}, {"lost_below", lost_below}};
}

DepthCentroidTracker::DepthCentroidTracker(const rrbench::ObjectModel& object, const rrbench::TrackerInit& init,
                                           const DepthCentroidOptions& options)
    : options_(options),
      diameter_(object.info.diameter),
      rotation_(init.cam_from_obj.rotation),
      translation_(init.cam_from_obj.translation) {
  const std::vector<Eigen::Vector3d> visible =
      PointsNear(init.frame, translation_, options_.search_radius * diameter_, init.visible_mask);
  first_points_ = static_cast<int>(visible.size());
  centre_from_surface_ = visible.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(translation_ - Centroid(visible));
}

rrbench::TrackResult DepthCentroidTracker::Track(const rrbench::Frame& frame) {
  const Eigen::Vector3d predicted = translation_ + velocity_;
  const std::vector<Eigen::Vector3d> points =
      PointsNear(frame, predicted - centre_from_surface_, options_.search_radius * diameter_);
  rrbench::TrackResult result;
  result.score = first_points_ > 0 ? std::min(1.0, static_cast<double>(points.size()) / first_points_) : 0.0;
  if (points.empty() || result.score < options_.lost_below) {
    result.state = rrbench::TrackState::kLost;
    velocity_.setZero();
  } else {
    const Eigen::Vector3d measured = Centroid(points) + centre_from_surface_;
    velocity_ = measured - translation_;
    translation_ = measured;
    result.state = rrbench::TrackState::kTracking;
  }
  result.cam_from_obj = rrbench::Rigid3d(rotation_, translation_);
  result.signals["points"] = static_cast<int>(points.size());
  return result;
}

}  // namespace custom
