#include "tracker/detect/detector.h"

namespace rrbench {

std::string ViewOutcome::Reason() const {
  std::string joined;
  for (const TemplateOutcome& outcome : templates) {
    if (outcome.added) continue;
    if (!joined.empty()) joined += "; ";
    joined += outcome.reason;
  }
  return joined;
}

double BoxIou(const cv::Rect2d& a, const cv::Rect2d& b) {
  if (a.area() <= 0.0 || b.area() <= 0.0) return 0.0;
  const double intersection = (a & b).area();
  const double union_area = a.area() + b.area() - intersection;
  return union_area > 0.0 ? intersection / union_area : 0.0;
}

std::vector<Detection> SuppressOverlaps(const std::vector<Detection>& detections, double max_iou, int keep) {
  std::vector<Detection> kept;
  for (const Detection& detection : detections) {
    if (static_cast<int>(kept.size()) >= keep) break;
    bool overlaps = false;
    for (const Detection& other : kept) {
      if (BoxIou(detection.box, other.box) > max_iou) {
        overlaps = true;
        break;
      }
    }
    if (!overlaps) kept.push_back(detection);
  }
  return kept;
}

}  // namespace rrbench
