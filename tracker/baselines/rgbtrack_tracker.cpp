#include "tracker/baselines/rgbtrack_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "tracker/core/mask_statistics.h"
#include "tracker/core/module_timing.h"
#include "tracker/refine/ranked_pose.h"

namespace rrbench {
namespace {

/// `box` grown about its centre by `factor` in each direction, clipped to the image.
cv::Rect Grown(const cv::Rect& box, double factor, const cv::Size& image) {
  const int dx = static_cast<int>(std::ceil(0.5 * (factor - 1.0) * box.width));
  const int dy = static_cast<int>(std::ceil(0.5 * (factor - 1.0) * box.height));
  return cv::Rect(box.x - dx, box.y - dy, box.width + 2 * dx, box.height + 2 * dy) & cv::Rect(cv::Point(0, 0), image);
}

}  // namespace

struct RGBTrackTracker::Candidate : RankedPose {
  cv::Rect silhouette_box;
  double iou = 0.0;  ///< of silhouette_box with the 2D box (0 without one)
  const char* source = "";
};

void RGBTrackOptions::Check(const std::string& source) const {
  viewpoint_model.Check(source + ".viewpoint_model");
  refiner.Check(source + ".refiner");
  mask_renderer.Check(source + ".mask_renderer");
  ranker.Check(source + ".ranker");
  box_tracker.Check(source + ".box_tracker");
  kalman.Check(source + ".kalman");
  detector.Check(source + ".detector");
  const auto unit = [&](double value, const char* key) {
    if (!(value >= 0.0 && value <= 1.0)) throw InputError(source, key, "expected a number in [0, 1]");
  };
  unit(min_box_iou, "min_box_iou");
  unit(lost_below_score, "lost_below_score");
  unit(box_reset_score, "box_reset_score");
  unit(reinit_min_score, "reinit_min_score");
  unit(view_min_score, "view_min_score");
  if (view_interval < 1) throw InputError(source, "view_interval", "expected an integer >= 1");
  if (!(search_region_sizes >= 1.0 && search_region_sizes <= 100.0)) {
    throw InputError(source, "search_region_sizes", "expected a number in [1, 100]");
  }
  if (full_frame_interval < 1) throw InputError(source, "full_frame_interval", "expected an integer >= 1");
  if (max_coast_frames < 0) throw InputError(source, "max_coast_frames", "expected an integer >= 0");
}

nlohmann::json RGBTrackOptions::ToJson() const {
  return {{"viewpoint_model", viewpoint_model.ToJson()},
          {"refiner", refiner.ToJson()},
          {"mask_renderer", mask_renderer.ToJson()},
          {"ranker", ranker.ToJson()},
          {"box_tracker", box_tracker.ToJson()},
          {"kalman", kalman.ToJson()},
          {"detector", detector.ToJson()},
          {"update_appearance", update_appearance},
          {"min_box_iou", min_box_iou},
          {"lost_below_score", lost_below_score},
          {"box_reset_score", box_reset_score},
          {"reinit_min_score", reinit_min_score},
          {"view_interval", view_interval},
          {"view_min_score", view_min_score},
          {"search_region_sizes", search_region_sizes},
          {"full_frame_interval", full_frame_interval},
          {"max_coast_frames", max_coast_frames}};
}

RGBTrackOptions RGBTrackOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  RGBTrackOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.ReadOptions("viewpoint_model", options.viewpoint_model);
  reader.ReadOptions("refiner", options.refiner);
  reader.ReadOptions("mask_renderer", options.mask_renderer);
  reader.ReadOptions("ranker", options.ranker);
  reader.ReadOptions("box_tracker", options.box_tracker);
  reader.ReadOptions("kalman", options.kalman);
  reader.ReadOptions("detector", options.detector);
  reader.Read("update_appearance", options.update_appearance);
  reader.Read("min_box_iou", options.min_box_iou);
  reader.Read("lost_below_score", options.lost_below_score);
  reader.Read("box_reset_score", options.box_reset_score);
  reader.Read("reinit_min_score", options.reinit_min_score);
  reader.Read("view_interval", options.view_interval);
  reader.Read("view_min_score", options.view_min_score);
  reader.Read("search_region_sizes", options.search_region_sizes);
  reader.Read("full_frame_interval", options.full_frame_interval);
  reader.Read("max_coast_frames", options.max_coast_frames);
  options.Check(source);
  return options;
}

RGBTrackTracker::RGBTrackTracker(const ObjectModel& object, const TrackerInit& init, const RGBTrackOptions& options,
                                 std::shared_ptr<const ViewpointModel> viewpoint_model)
    : options_(options),
      diameter_(object.info.diameter > 0.0 ? object.info.diameter : ComputeModelInfo(object.mesh).diameter),
      bounding_radius_(viewpoint_model->bounding_radius()),
      refiner_(viewpoint_model, diameter_, options.refiner),
      mask_renderer_(object.mesh, options.mask_renderer),
      ranker_(diameter_, options.ranker),
      box_tracker_(options.box_tracker),
      kalman_(init.cam_from_obj, diameter_, options.kalman),
      detector_(std::make_unique<LineModDetector>(options.detector)),
      last_good_(init.cam_from_obj) {
  options_.Check();
  if (init.visible_mask.empty() || cv::countNonZero(init.visible_mask) == 0) {
    throw InputError("", "rgbtrack: first visible mask",
                     "some visible pixels of the object in the episode's first image (its box is tracked from there)");
  }
  refiner_.InitializeAppearance(init.frame, init.visible_mask);
  const cv::Rect box = cv::boundingRect(init.visible_mask);
  box_tracker_.Init(init.frame.rgb, box);
  detector_.AddView(init.frame, init.visible_mask, init.cam_from_obj);
  const MaskRender render = mask_renderer_.Render(init.cam_from_obj, init.frame.intrinsics);
  const cv::Rect silhouette = render.empty() ? box : SilhouetteBox(render);
  last_size_px_ = std::sqrt(static_cast<double>(std::max(1, silhouette.area())));
  if (init.cam_from_obj.translation.z() > 0.0) {
    origin_offset_ = (init.frame.intrinsics.Project(init.cam_from_obj.translation) - RectCentre(silhouette)) / last_size_px_;
  }
}

RGBTrackTracker::~RGBTrackTracker() = default;

RGBTrackTracker::Candidate RGBTrackTracker::Evaluate(const Frame& frame, const Rigid3d& initial,
                                                     const std::optional<cv::Rect>& box, TrackResult& result) const {
  Candidate candidate;
  static_cast<RankedPose&>(candidate) =
      RefineAndRank(refiner_, mask_renderer_, ranker_, frame, initial, result.module_ms);
  candidate.silhouette_box = SilhouetteBox(candidate.render);
  if (box) candidate.iou = BoxIou(candidate.silhouette_box, *box);
  return candidate;
}

Rigid3d RGBTrackTracker::Recentre(const Rigid3d& predicted, const cv::Rect& box, const Intrinsics& k) const {
  const double size = std::sqrt(static_cast<double>(box.area()));
  const Eigen::Vector2d origin_px = RectCentre(box) + origin_offset_ * size;
  const double depth = predicted.translation.z() > 0.0 ? predicted.translation.z() : last_good_.translation.z();
  return Rigid3d(predicted.rotation, k.BackProject(origin_px, depth));
}

void RGBTrackTracker::Keep(const Frame& frame, const Candidate& candidate, bool reinitialised, TrackResult& result) {
  const Rigid3d& pose = candidate.refined.cam_from_obj;
  TimingClock::time_point start = TimingClock::now();
  if (reinitialised) {
    kalman_.Reset(pose);
  } else {
    kalman_.Correct(pose);
  }
  Charge(result.module_ms, "kalman", start);
  good_ = true;
  last_good_ = pose;
  if (!candidate.silhouette_box.empty() && pose.translation.z() > 0.0) {
    last_size_px_ = std::sqrt(static_cast<double>(candidate.silhouette_box.area()));
    origin_offset_ = (frame.intrinsics.Project(pose.translation) - RectCentre(candidate.silhouette_box)) / last_size_px_;
  }
  if (options_.update_appearance && candidate.refined.converged) {
    start = TimingClock::now();
    refiner_.UpdateAppearance(frame, pose);
    Charge(result.module_ms, "appearance", start);
  }
  if (frame_index_ - last_view_frame_ >= options_.view_interval && candidate.rank.score >= options_.view_min_score) {
    start = TimingClock::now();
    const ViewOutcome outcome = detector_.AddView(frame, FullResolutionMask(candidate.render, frame.rgb.size()), pose);
    Charge(result.module_ms, "detector_view", start);
    if (outcome.added) last_view_frame_ = frame_index_;
  }
  result.cam_from_obj = pose;
  result.state = TrackState::kTracking;
  result.score = candidate.rank.score;
}

bool RGBTrackTracker::RestartBoxTracker(const Frame& frame, const cv::Rect& box, TrackResult& result) {
  if ((box & cv::Rect(cv::Point(0, 0), frame.rgb.size())).empty()) return false;
  const TimingClock::time_point start = TimingClock::now();
  box_tracker_.Init(frame.rgb, box);
  Charge(result.module_ms, "box_tracker", start);
  return true;
}

TrackResult RGBTrackTracker::Track(const Frame& frame) {
  ++frame_index_;
  TrackResult result;
  TimingClock::time_point start = TimingClock::now();
  const Rigid3d predicted = kalman_.Predict();
  Charge(result.module_ms, "kalman", start);
  std::optional<cv::Rect> box;
  if (box_tracker_.initialised()) {
    start = TimingClock::now();
    box = box_tracker_.Update(frame.rgb);
    Charge(result.module_ms, "box_tracker", start);
  }
  if (!box) return Redetect(frame, predicted, std::move(result));
  lost_frames_ = 0;
  const Intrinsics& k = frame.intrinsics;
  result.signals["box"] = {box->x, box->y, box->width, box->height};

  std::vector<Candidate> candidates;
  candidates.push_back(Evaluate(frame, Recentre(predicted, *box, k), box, result));
  candidates.back().source = "prediction";
  if (!good_) {
    // Re-initialising on the box (RGBTrack re-registers on the mask): the last good rotation
    // there, and the detector's best match inside the box's surroundings.
    candidates.push_back(Evaluate(frame, Recentre(Rigid3d(last_good_.rotation, predicted.translation), *box, k), box,
                                  result));
    candidates.back().source = "last_rotation";
    start = TimingClock::now();
    const std::vector<Detection> found =
        detector_.detector().Detect(frame.rgb, Grown(*box, 2.0, frame.rgb.size()), std::sqrt(box->area()));
    Charge(result.module_ms, "detect", start);
    if (!found.empty()) {
      if (const std::optional<Rigid3d> initial = detector_.PoseOf(found.front(), frame, 0.5 * bounding_radius_)) {
        candidates.push_back(Evaluate(frame, *initial, box, result));
        candidates.back().source = "detect";
      }
    }
  }
  const auto best = std::max_element(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.rank.score < b.rank.score;
  });
  const double needed = good_ ? options_.lost_below_score : options_.reinit_min_score;
  result.signals.update({{"iou", best->iou}, {"source", best->source}, {"reinitialising", !good_}});
  if (best->iou >= options_.min_box_iou && best->rank.score >= needed) {
    Keep(frame, *best, !good_, result);
    return result;
  }
  if (best->rank.score >= options_.box_reset_score && RestartBoxTracker(frame, best->silhouette_box, result)) {
    result.signals["box_reset"] = true;
    Keep(frame, *best, !good_, result);
    return result;
  }
  // The pose disagrees with the box: output it, say lost, and re-initialise from the next frame.
  good_ = false;
  result.cam_from_obj = best->refined.cam_from_obj;
  result.state = TrackState::kLost;
  result.score = best->rank.score;
  return result;
}

TrackResult RGBTrackTracker::Redetect(const Frame& frame, const Rigid3d& predicted, TrackResult result) {
  ++lost_frames_;
  const Intrinsics& k = frame.intrinsics;
  const cv::Size image = frame.rgb.size();
  const double size = std::max(4.0, last_size_px_);
  // The detector about the prediction, and over the whole frame every full_frame_interval frames.
  TimingClock::time_point start = TimingClock::now();
  std::vector<Detection> found;
  if (predicted.translation.z() > 0.0) {
    const Eigen::Vector2d centre = k.Project(predicted.translation);
    const double half = 0.5 * options_.search_region_sizes * size;
    const cv::Rect region = cv::Rect(static_cast<int>(std::floor(centre.x() - half)),
                                     static_cast<int>(std::floor(centre.y() - half)),
                                     static_cast<int>(std::ceil(2.0 * half)), static_cast<int>(std::ceil(2.0 * half))) &
                            cv::Rect(cv::Point(0, 0), image);
    if (!region.empty()) found = detector_.detector().Detect(frame.rgb, region, size);
  }
  if ((lost_frames_ - 1) % options_.full_frame_interval == 0) {
    for (const Detection& detection : detector_.detector().Detect(frame.rgb, cv::Rect(cv::Point(0, 0), image), size)) {
      found.push_back(detection);
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const Detection& a, const Detection& b) { return a.score > b.score; });
  found = SuppressOverlaps(found, options_.detector.nms_iou, 2);
  Charge(result.module_ms, "detect", start);
  result.signals["detections"] = found.size();

  std::optional<Candidate> best;
  for (const Detection& detection : found) {
    const std::optional<Rigid3d> initial = detector_.PoseOf(detection, frame, 0.5 * bounding_radius_);
    if (!initial) continue;
    const cv::Rect box = cv::Rect(cv::Rect2d(std::round(detection.box.x), std::round(detection.box.y),
                                             std::round(detection.box.width), std::round(detection.box.height)));
    Candidate candidate = Evaluate(frame, *initial, box, result);
    candidate.source = "detect";
    if (!best || candidate.rank.score > best->rank.score) best = std::move(candidate);
  }
  // Re-found: the box tracker restarts on the pose's silhouette.
  if (best && best->iou >= options_.min_box_iou && best->rank.score >= options_.reinit_min_score &&
      RestartBoxTracker(frame, best->silhouette_box, result)) {
    lost_frames_ = 0;
    coast_.reset();
    result.signals["redetected"] = true;
    Keep(frame, *best, true, result);
    return result;
  }
  // Coasting on the filter's prediction (RGBTrack outputs it while the mask is missing), then held.
  if (lost_frames_ <= options_.max_coast_frames || !coast_) {
    coast_ = predicted;
  } else {
    kalman_.Reset(*coast_);
  }
  good_ = false;
  result.cam_from_obj = coast_;
  result.state = TrackState::kLost;
  result.score = best ? best->rank.score : 0.0;
  return result;
}

}  // namespace rrbench
