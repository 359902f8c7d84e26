#include "tracker/detect/posed_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tracker/core/mask_statistics.h"
#include "tracker/core/viewpoint_compensation.h"

namespace rrbench {

PosedDetector::PosedDetector(std::unique_ptr<Detector> detector) : detector_(std::move(detector)) {
  if (!detector_) throw std::invalid_argument("PosedDetector: no detector");
}

ViewOutcome PosedDetector::AddView(const Frame& frame, const cv::Mat& mask, const Rigid3d& cam_from_obj) {
  const double origin_depth = cam_from_obj.translation.z();
  if (!(origin_depth > 0.0)) {
    ViewOutcome refused;
    refused.templates.push_back({false, -1, 1.0, 0, "the object's origin is not in front of the camera"});
    return refused;
  }
  const ViewOutcome outcome = detector_->AddView(frame.rgb, mask, static_cast<int>(views_.size()));
  if (!outcome.added) return outcome;
  PosedView view;
  const Eigen::Vector2d origin_px = frame.intrinsics.Project(cam_from_obj.translation);
  view.centred_rotation = ViewpointCompensation(frame.intrinsics, origin_px).transpose() * cam_from_obj.rotation;
  const cv::Rect box = cv::boundingRect(mask);
  view.origin_offset = (origin_px - MaskBoxCentre(mask)) / std::sqrt(static_cast<double>(box.area()));
  view.origin_depth = origin_depth;
  view.focal_px = frame.intrinsics.fx;
  const double surface = frame.depth.empty() ? 0.0 : MedianDepthInMask(frame.depth, mask);
  if (surface > 0.0) view.depth_offset = origin_depth - surface;
  views_.push_back(view);
  return outcome;
}

std::optional<Rigid3d> PosedDetector::PoseOf(const Detection& detection, const Frame& frame,
                                             double default_depth_offset) const {
  if (detection.view < 0 || detection.view >= view_count()) {
    throw std::invalid_argument("PosedDetector::PoseOf: a detection of an unknown view");
  }
  const Intrinsics& k = frame.intrinsics;
  const PosedView& view = views_[detection.view];
  const Eigen::Vector2d box_centre(detection.box.x + 0.5 * (detection.box.width - 1.0),
                                   detection.box.y + 0.5 * (detection.box.height - 1.0));
  const Eigen::Vector2d origin_px = box_centre + view.origin_offset * std::sqrt(detection.box.area());
  double depth = view.origin_depth * (k.fx / view.focal_px) / detection.scale;
  const double offset = std::isnan(view.depth_offset) ? default_depth_offset : view.depth_offset;
  const double surface = SurfaceDepthNear(frame.depth, detection.box, depth - offset);
  if (surface > 0.0) depth = surface + offset;
  if (!(depth > 0.0)) return std::nullopt;
  const Eigen::Matrix3d rotation = ViewpointCompensation(k, origin_px) * view.centred_rotation;
  return Rigid3d(rotation, k.BackProject(origin_px, depth));
}

double SurfaceDepthNear(const cv::Mat& depth, const cv::Rect2d& box, double guess) {
  if (depth.empty() || !(guess > 0.0)) return 0.0;
  const cv::Rect centre = cv::Rect(cv::Rect2d(box.x + 0.25 * box.width, box.y + 0.25 * box.height,
                                              0.5 * box.width, 0.5 * box.height)) &
                          cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<float> near;
  for (int y = centre.y; y < centre.y + centre.height; ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = centre.x; x < centre.x + centre.width; ++x) {
      if (row[x] > 0.0f && std::abs(row[x] - guess) < 0.4 * guess) near.push_back(row[x]);
    }
  }
  if (near.empty()) return 0.0;
  std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
  return near[near.size() / 2];
}

}  // namespace rrbench
