#include "tracker/rrtrack/rrtrack_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "tracker/core/mask_statistics.h"
#include "tracker/core/module_timing.h"
#include "tracker/rrtrack/box_segmenter.h"

namespace rrbench {
namespace {

/// P, S and IoU of an observed full-frame mask against a rendered silhouette, on the render's
/// grid. Observed pixels outside the render's crop count in |M| (they are unexplained).
MaskAgreement Agreement(const Segmentation& observed, const MaskRender& render) {
  MaskAgreement agreement;
  if (observed.empty() || render.empty()) {
    agreement.observed_area = observed.area;
    agreement.rendered_area = render.area;
    return agreement;
  }
  const cv::Mat observed_on_grid = SampleOnGrid(observed.mask, render);
  agreement = CompareMasks(observed_on_grid, render.mask);
  const cv::Rect crop = render.FullResolutionRoi() & cv::Rect(0, 0, observed.mask.cols, observed.mask.rows);
  const int outside = observed.area - cv::countNonZero(observed.mask(crop));
  const double observed_area = agreement.observed_area + outside * render.scale * render.scale;
  const double intersection = agreement.precision * agreement.observed_area;
  agreement.precision = observed_area > 0.0 ? intersection / observed_area : 0.0;
  const double union_area = observed_area + agreement.rendered_area - intersection;
  agreement.iou = union_area > 0.0 ? intersection / union_area : 0.0;
  return agreement;
}

/// Whether two poses agree within the recovery confirmation's bounds.
bool PosesAgree(const Rigid3d& a, const Rigid3d& b, const RRTrackOptions& options, double diameter) {
  return (a.translation - b.translation).norm() <= options.confirm_translation_diameters * diameter &&
         RotationAngle(a.rotation, b.rotation) <= options.confirm_rotation_deg * M_PI / 180.0;
}

void CheckRule(const ThresholdRule& rule, const std::string& source, const char* name) {
  rule.Check(source + ": " + name);
}

/// The ranker's cues as the logs carry them (a tracking frame's signals.rank, a recovery
/// hypothesis' features; docs/episode_format.md), each number passed through `number`.
nlohmann::json RankCuesLog(const RankScore& rank, double (*number)(double)) {
  return {{"depth_inliers", number(rank.depth_inliers)},
          {"free_space", number(rank.free_space)},
          {"silhouette", number(rank.silhouette)},
          {"color", number(rank.color)},
          {"visible_share", number(rank.visible_share)},
          {"compared_pixels", rank.compared_pixels}};
}

double AsIs(double value) { return value; }

}  // namespace

/// A refined pose with its rendered silhouette and how well it explains an observation.
struct RRTrackTracker::Hypothesis {
  RefineResult refined;
  MaskRender render;
  MaskAgreement agreement;
};

void RRTrackOptions::Check(const std::string& source) const {
  viewpoint_model.Check(source + ": viewpoint_model");
  refiner.Check(source + ": refiner");
  mask_renderer.Check(source + ": mask_renderer");
  ranker.Check(source + ": ranker");
  segmenter.Check(source + ": segmenter");
  if (backbone != "color_depth" && backbone != "box") {
    throw InputError(source, "backbone", "\"color_depth\" or \"box\" (got \"" + backbone + "\")");
  }
  box_tracker.Check(source + ": box_tracker");
  template_bank.Check(source + ": template_bank");
  detector.Check(source + ": detector");
  depth_proposals.Check(source + ": depth_proposals");
  flow.Check(source + ": flow");
  if (ungated_write_interval < 1) throw InputError(source, "ungated_write_interval", "expected >= 1");
  if (!(statistics_rate > 0.0 && statistics_rate <= 1.0)) {
    throw InputError(source, "statistics_rate", "expected a number in (0, 1]");
  }
  if (statistics_warmup < 1) throw InputError(source, "statistics_warmup", "expected >= 1");
  CheckRule(precision_track, source, "precision_track");
  CheckRule(precision_floor, source, "precision_floor");
  CheckRule(precision_stagnation, source, "precision_stagnation");
  CheckRule(precision_long, source, "precision_long");
  CheckRule(support_long, source, "support_long");
  CheckRule(precision_short, source, "precision_short");
  CheckRule(entropy_short, source, "entropy_short");
  CheckRule(precision_bank, source, "precision_bank");
  CheckRule(support_bank, source, "support_bank");
  CheckRule(similarity_offline, source, "similarity_offline");
  CheckRule(similarity_online, source, "similarity_online");
  CheckRule(support_accept, source, "support_accept");
  if (!(snap_min_area_px >= 0.0)) throw InputError(source, "snap_min_area_px", "expected >= 0");
  if (!(lost_min_area_px >= 0.0)) throw InputError(source, "lost_min_area_px", "expected >= 0");
  if (!(lost_below_score >= 0.0 && lost_below_score < 1.0)) {
    throw InputError(source, "lost_below_score", "expected a number in [0, 1) (0: no bound)");
  }
  if (loss_confirm_frames < 1) throw InputError(source, "loss_confirm_frames", "expected >= 1");
  if (stagnation_window < 1) throw InputError(source, "stagnation_window", "expected >= 1");
  if (!(stagnation_rotation_deg > 0.0)) throw InputError(source, "stagnation_rotation_deg", "expected > 0");
  if (!(stagnation_translation_diameters > 0.0)) {
    throw InputError(source, "stagnation_translation_diameters", "expected > 0");
  }
  if (!(velocity_gain >= 0.0 && velocity_gain <= 2.0)) {
    throw InputError(source, "velocity_gain", "expected a number in [0, 2]");
  }
  if (!(min_search_margin_px >= 0.0)) throw InputError(source, "min_search_margin_px", "expected >= 0");
  if (retrieval_k < 1) throw InputError(source, "retrieval_k", "expected >= 1");
  if (recovery_masks < 1) throw InputError(source, "recovery_masks", "expected >= 1");
  if (search_candidates < recovery_masks) {
    throw InputError(source, "search_candidates", "expected >= recovery_masks");
  }
  if (fallback_k < 0) throw InputError(source, "fallback_k", "expected >= 0");
  if (!(refinement_tolerance >= 0.0)) throw InputError(source, "refinement_tolerance", "expected >= 0");
  if (!(accept_min_depth_inliers >= 0.0 && accept_min_depth_inliers <= 1.0)) {
    throw InputError(source, "accept_min_depth_inliers", "expected a number in [0, 1]");
  }
  if (!(accept_min_score >= 0.0 && accept_min_score < 1.0)) {
    throw InputError(source, "accept_min_score", "expected a number in [0, 1)");
  }
  if (!(max_recovery_shift_diameters > 0.0)) {
    throw InputError(source, "max_recovery_shift_diameters", "expected > 0");
  }
  if (recovery_final_iterations < -1) {
    throw InputError(source, "recovery_final_iterations", "expected >= 0 (-1: the refiner's max_final_iterations)");
  }
  if (finish_hypotheses < 0) throw InputError(source, "finish_hypotheses", "expected >= 0 (0: none)");
  if (log_recovery_hypotheses < 0) throw InputError(source, "log_recovery_hypotheses", "expected >= 0");
  if (detect_hypotheses < 1) throw InputError(source, "detect_hypotheses", "expected >= 1");
  if (depth_proposal_regions < 1) throw InputError(source, "depth_proposal_regions", "expected >= 1");
  if (detect_fallback_interval < 1) throw InputError(source, "detect_fallback_interval", "expected >= 1");
  if (!(detect_region_sizes > 0.0)) throw InputError(source, "detect_region_sizes", "expected > 0");
  if (!(detect_budget_px >= 1000.0)) throw InputError(source, "detect_budget_px", "expected >= 1000");
  if (!(strong_margin >= 0.0)) throw InputError(source, "strong_margin", "expected >= 0");
  if (!(strong_depth_inliers >= 0.0 && strong_depth_inliers <= 1.0)) {
    throw InputError(source, "strong_depth_inliers", "expected a number in [0, 1]");
  }
  if (confirm_frames < 1) throw InputError(source, "confirm_frames", "expected >= 1");
  if (!(weak_accept_min_score >= 0.0 && weak_accept_min_score < 1.0)) {
    throw InputError(source, "weak_accept_min_score", "expected a number in [0, 1) (0: off)");
  }
  if (weak_confirm_frames < 2) throw InputError(source, "weak_confirm_frames", "expected >= 2");
  if (consensus_supporters < 0) throw InputError(source, "consensus_supporters", "expected >= 0 (0: off)");
  if (!(consensus_min_score >= 0.0 && consensus_min_score <= 1.0)) {
    throw InputError(source, "consensus_min_score", "expected a number in [0, 1]");
  }
  if (!(consensus_min_identity >= 0.0 && consensus_min_identity <= 1.0)) {
    throw InputError(source, "consensus_min_identity", "expected a number in [0, 1]");
  }
  if (!(accept_min_identity >= 0.0 && accept_min_identity <= 1.0)) {
    throw InputError(source, "accept_min_identity", "expected a number in [0, 1] (0: off)");
  }
  if (!(confirm_translation_diameters > 0.0)) {
    throw InputError(source, "confirm_translation_diameters", "expected > 0");
  }
  if (!(confirm_rotation_deg > 0.0)) throw InputError(source, "confirm_rotation_deg", "expected > 0");
  if (turn_hypotheses < 0) throw InputError(source, "turn_hypotheses", "expected >= 0 (0: off)");
  if (!(turn_extent_tolerance >= 0.0 && turn_extent_tolerance < 1.0)) {
    throw InputError(source, "turn_extent_tolerance", "expected a relative difference in [0, 1)");
  }
  if (!(floor_loss_below_score > 0.0 && floor_loss_below_score <= 1.0)) {
    throw InputError(source, "floor_loss_below_score", "expected a number in (0, 1] (1: the floor alone)");
  }
  if (bank_write_interval < 1) throw InputError(source, "bank_write_interval", "expected >= 1");
  if (similarity_probe_interval < 1) throw InputError(source, "similarity_probe_interval", "expected >= 1");
}

nlohmann::json RRTrackOptions::ToJson() const {
  return {{"viewpoint_model", viewpoint_model.ToJson()},
          {"refiner", refiner.ToJson()},
          {"mask_renderer", mask_renderer.ToJson()},
          {"ranker", ranker.ToJson()},
          {"segmenter", segmenter.ToJson()},
          {"backbone", backbone},
          {"box_tracker", box_tracker.ToJson()},
          {"template_bank", template_bank.ToJson()},
          {"detector", detector.ToJson()},
          {"depth_proposals", depth_proposals.ToJson()},
          {"flow", flow.ToJson()},
          {"use_recovery", use_recovery},
          {"use_memory_gates", use_memory_gates},
          {"ungated_write_interval", ungated_write_interval},
          {"use_adaptive_thresholds", use_adaptive_thresholds},
          {"use_snap", use_snap},
          {"statistics_rate", statistics_rate},
          {"statistics_warmup", statistics_warmup},
          {"precision_track", precision_track.ToJson()},
          {"precision_floor", precision_floor.ToJson()},
          {"precision_stagnation", precision_stagnation.ToJson()},
          {"precision_long", precision_long.ToJson()},
          {"support_long", support_long.ToJson()},
          {"precision_short", precision_short.ToJson()},
          {"entropy_short", entropy_short.ToJson()},
          {"precision_bank", precision_bank.ToJson()},
          {"support_bank", support_bank.ToJson()},
          {"similarity_offline", similarity_offline.ToJson()},
          {"similarity_online", similarity_online.ToJson()},
          {"support_accept", support_accept.ToJson()},
          {"snap_min_area_px", snap_min_area_px},
          {"lost_min_area_px", lost_min_area_px},
          {"lost_below_score", lost_below_score},
          {"loss_confirm_frames", loss_confirm_frames},
          {"stagnation_window", stagnation_window},
          {"stagnation_rotation_deg", stagnation_rotation_deg},
          {"stagnation_translation_diameters", stagnation_translation_diameters},
          {"velocity_gain", velocity_gain},
          {"min_search_margin_px", min_search_margin_px},
          {"use_flow_prior", use_flow_prior},
          {"retrieval_k", retrieval_k},
          {"recovery_masks", recovery_masks},
          {"search_candidates", search_candidates},
          {"fallback_k", fallback_k},
          {"max_recovery_shift_diameters", max_recovery_shift_diameters},
          {"recovery_final_iterations", recovery_final_iterations},
          {"finish_hypotheses", finish_hypotheses},
          {"local_hypothesis", local_hypothesis},
          {"refinement_tolerance", refinement_tolerance},
          {"accept_min_depth_inliers", accept_min_depth_inliers},
          {"accept_min_score", accept_min_score},
          {"log_recovery_hypotheses", log_recovery_hypotheses},
          {"use_detector", use_detector},
          {"detect_hypotheses", detect_hypotheses},
          {"use_depth_proposals", use_depth_proposals},
          {"depth_proposal_regions", depth_proposal_regions},
          {"detect_region_sizes", detect_region_sizes},
          {"detect_retrieval", detect_retrieval},
          {"detect_fallback_interval", detect_fallback_interval},
          {"detect_budget_px", detect_budget_px},
          {"full_frame_search", full_frame_search},
          {"strong_margin", strong_margin},
          {"strong_depth_inliers", strong_depth_inliers},
          {"confirm_frames", confirm_frames},
          {"weak_accept_min_score", weak_accept_min_score},
          {"weak_confirm_frames", weak_confirm_frames},
          {"consensus_supporters", consensus_supporters},
          {"consensus_min_score", consensus_min_score},
          {"consensus_min_identity", consensus_min_identity},
          {"accept_min_identity", accept_min_identity},
          {"confirm_translation_diameters", confirm_translation_diameters},
          {"confirm_rotation_deg", confirm_rotation_deg},
          {"turn_hypotheses", turn_hypotheses},
          {"turn_extent_tolerance", turn_extent_tolerance},
          {"floor_loss_below_score", floor_loss_below_score},
          {"bank_write_interval", bank_write_interval},
          {"similarity_probe_interval", similarity_probe_interval}};
}

RRTrackOptions RRTrackOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  RRTrackOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.ReadOptions("viewpoint_model", options.viewpoint_model);
  reader.ReadOptions("refiner", options.refiner);
  reader.ReadOptions("mask_renderer", options.mask_renderer);
  reader.ReadOptions("ranker", options.ranker);
  if (reader.Has("backbone")) options.backbone = reader["backbone"].String();
  reader.ReadOptions("box_tracker", options.box_tracker);
  reader.ReadOptions("segmenter", options.segmenter);
  reader.ReadOptions("template_bank", options.template_bank);
  reader.ReadOptions("detector", options.detector);
  reader.ReadOptions("depth_proposals", options.depth_proposals);
  reader.ReadOptions("flow", options.flow);
  auto rule = [&](const char* key, ThresholdRule& value) {
    if (reader.Has(key)) value = ThresholdRule::FromJson(json.at(key), source + ": " + key, value);
  };
  reader.Read("use_recovery", options.use_recovery);
  reader.Read("use_memory_gates", options.use_memory_gates);
  reader.Read("ungated_write_interval", options.ungated_write_interval);
  reader.Read("use_adaptive_thresholds", options.use_adaptive_thresholds);
  reader.Read("use_snap", options.use_snap);
  reader.Read("statistics_rate", options.statistics_rate);
  reader.Read("statistics_warmup", options.statistics_warmup);
  rule("precision_track", options.precision_track);
  rule("precision_floor", options.precision_floor);
  rule("precision_stagnation", options.precision_stagnation);
  rule("precision_long", options.precision_long);
  rule("support_long", options.support_long);
  rule("precision_short", options.precision_short);
  rule("entropy_short", options.entropy_short);
  rule("precision_bank", options.precision_bank);
  rule("support_bank", options.support_bank);
  rule("similarity_offline", options.similarity_offline);
  rule("similarity_online", options.similarity_online);
  rule("support_accept", options.support_accept);
  reader.Read("snap_min_area_px", options.snap_min_area_px);
  reader.Read("lost_min_area_px", options.lost_min_area_px);
  reader.Read("lost_below_score", options.lost_below_score);
  reader.Read("loss_confirm_frames", options.loss_confirm_frames);
  reader.Read("stagnation_window", options.stagnation_window);
  reader.Read("stagnation_rotation_deg", options.stagnation_rotation_deg);
  reader.Read("stagnation_translation_diameters", options.stagnation_translation_diameters);
  reader.Read("velocity_gain", options.velocity_gain);
  reader.Read("min_search_margin_px", options.min_search_margin_px);
  reader.Read("use_flow_prior", options.use_flow_prior);
  reader.Read("retrieval_k", options.retrieval_k);
  reader.Read("recovery_masks", options.recovery_masks);
  reader.Read("search_candidates", options.search_candidates);
  reader.Read("fallback_k", options.fallback_k);
  reader.Read("max_recovery_shift_diameters", options.max_recovery_shift_diameters);
  reader.Read("recovery_final_iterations", options.recovery_final_iterations);
  reader.Read("finish_hypotheses", options.finish_hypotheses);
  reader.Read("local_hypothesis", options.local_hypothesis);
  reader.Read("refinement_tolerance", options.refinement_tolerance);
  reader.Read("accept_min_depth_inliers", options.accept_min_depth_inliers);
  reader.Read("accept_min_score", options.accept_min_score);
  reader.Read("log_recovery_hypotheses", options.log_recovery_hypotheses);
  reader.Read("use_detector", options.use_detector);
  reader.Read("detect_hypotheses", options.detect_hypotheses);
  reader.Read("use_depth_proposals", options.use_depth_proposals);
  reader.Read("depth_proposal_regions", options.depth_proposal_regions);
  reader.Read("detect_region_sizes", options.detect_region_sizes);
  reader.Read("detect_retrieval", options.detect_retrieval);
  reader.Read("detect_fallback_interval", options.detect_fallback_interval);
  reader.Read("detect_budget_px", options.detect_budget_px);
  reader.Read("full_frame_search", options.full_frame_search);
  reader.Read("strong_margin", options.strong_margin);
  reader.Read("strong_depth_inliers", options.strong_depth_inliers);
  reader.Read("confirm_frames", options.confirm_frames);
  reader.Read("weak_accept_min_score", options.weak_accept_min_score);
  reader.Read("weak_confirm_frames", options.weak_confirm_frames);
  reader.Read("consensus_supporters", options.consensus_supporters);
  reader.Read("consensus_min_score", options.consensus_min_score);
  reader.Read("consensus_min_identity", options.consensus_min_identity);
  reader.Read("accept_min_identity", options.accept_min_identity);
  reader.Read("confirm_translation_diameters", options.confirm_translation_diameters);
  reader.Read("confirm_rotation_deg", options.confirm_rotation_deg);
  reader.Read("turn_hypotheses", options.turn_hypotheses);
  reader.Read("turn_extent_tolerance", options.turn_extent_tolerance);
  reader.Read("floor_loss_below_score", options.floor_loss_below_score);
  reader.Read("bank_write_interval", options.bank_write_interval);
  reader.Read("similarity_probe_interval", options.similarity_probe_interval);
  options.Check(source);
  return options;
}

RRTrackTracker::RRTrackTracker(const ObjectModel& object, const TrackerInit& init,
                               const RRTrackOptions& options,
                               std::shared_ptr<const ViewpointModel> viewpoint_model,
                               std::shared_ptr<const TemplateBank> offline_bank)
    : options_(options),
      diameter_(object.info.diameter > 0.0 ? object.info.diameter : ComputeModelInfo(object.mesh).diameter),
      bounding_radius_(viewpoint_model->bounding_radius()),
      center_in_obj_(viewpoint_model->center_in_obj()),
      refiner_(viewpoint_model, diameter_, options.refiner),
      mask_renderer_(object.mesh, options.mask_renderer),
      ranker_(diameter_, options.ranker),
      offline_bank_(std::move(offline_bank)),
      online_bank_(options.template_bank),
      precision_(options.statistics_rate, options.statistics_warmup),
      support_(options.statistics_rate, options.statistics_warmup),
      entropy_(options.statistics_rate, options.statistics_warmup),
      offline_similarity_(options.statistics_rate, options.statistics_warmup),
      online_similarity_(options.statistics_rate, options.statistics_warmup),
      flow_(options.flow) {
  options_.Check();
  // Bad input, not a broken precondition: a foreign dataset can start an episode where nothing is
  // visible, and `rrbench track` should say so in one line (the segmenter would throw
  // std::invalid_argument, an "internal error").
  if (init.visible_mask.empty() || cv::countNonZero(init.visible_mask) == 0) {
    throw InputError("", "rrtrack: first visible mask",
                     "some visible pixels of the object in the episode's first image (its appearance is learnt there)");
  }
  refiner_.InitializeAppearance(init.frame, init.visible_mask);
  identity_ = HueSaturationHistogram(init.frame.rgb, init.visible_mask);
  if (options_.turn_hypotheses > 0) {
    const ModelInfo box = object.info.size.isZero() ? ComputeModelInfo(object.mesh) : object.info;
    box_center_in_obj_ = box.min + 0.5 * box.size;
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d unit = Eigen::Vector3d::Unit(axis);
      const double a = box.size[(axis + 1) % 3], b = box.size[(axis + 2) % 3];
      if (std::abs(a - b) <= options_.turn_extent_tolerance * std::max(a, b)) {
        for (const double quarters : {1.0, 2.0, 3.0}) {
          turns_.push_back(Eigen::AngleAxisd(0.5 * M_PI * quarters, unit).toRotationMatrix());
        }
      }
    }
  }
  const Eigen::Vector3d view_in_obj = ViewDirectionInObj(init.cam_from_obj, center_in_obj_);
  segmenter_ = std::make_unique<ColorDepthSegmenter>(init.frame, init.visible_mask, view_in_obj,
                                                     diameter_, options.segmenter);
  if (options_.backbone == "box") {
    segmenter_ = std::make_unique<BoxSegmenter>(std::move(segmenter_), init.frame, init.visible_mask, options.box_tracker);
  }
  if (!offline_bank_ && options_.use_recovery) {
    offline_bank_ = std::make_shared<const TemplateBank>(
        TemplateBank::BuildOffline(object.mesh, init.frame.intrinsics, options.template_bank));
  }
  if (options_.use_recovery && cv::countNonZero(init.visible_mask) > 0) {
    const Descriptor descriptor = ComputeDescriptor(init.visible_mask, init.frame.depth, init.frame.intrinsics, options.template_bank);
    const Eigen::Matrix3d compensation =
        ViewpointCompensation(init.frame.intrinsics, MaskBoxCentre(init.visible_mask));
    if (descriptor.size() > 0) online_bank_.AddAnchor(descriptor, compensation.transpose() * init.cam_from_obj.rotation);
  }
  if (options_.use_recovery && options_.use_detector) {
    detector_ = std::make_unique<PosedDetector>(std::make_unique<LineModDetector>(options_.detector));
    AddDetectorView(init.frame, init.visible_mask, init.cam_from_obj, nullptr);
  }
  history_.push_back(init.cam_from_obj);
  if (options_.use_flow_prior) {
    cv::cvtColor(init.frame.rgb, previous_gray_, cv::COLOR_BGR2GRAY);
    previous_silhouette_ = FullResolutionMask(mask_renderer_.Render(init.cam_from_obj, init.frame.intrinsics),
                                              init.frame.rgb.size());
  }
  reference_area_px_ = std::max(1, cv::countNonZero(init.visible_mask));
  reference_depth_ = init.cam_from_obj.translation.z();
}

double RRTrackTracker::Threshold(const EmaMad& statistic, const ThresholdRule& rule, bool upper) const {
  return upper ? statistic.Upper(rule, options_.use_adaptive_thresholds)
               : statistic.Lower(rule, options_.use_adaptive_thresholds);
}

Rigid3d RRTrackTracker::Predict() const {
  const Rigid3d& last = history_.back();
  if (history_.size() < 2 || options_.velocity_gain == 0.0) return last;
  const Rigid3d& before = history_[history_.size() - 2];
  // Constant velocity, rotation about the object's own origin.
  const Eigen::Matrix3d turn = last.rotation * before.rotation.transpose();
  const Eigen::AngleAxisd angle_axis(turn);
  const Eigen::Matrix3d scaled =
      Eigen::AngleAxisd(options_.velocity_gain * angle_axis.angle(), angle_axis.axis()).toRotationMatrix();
  return Rigid3d(NearestRotation(scaled * last.rotation),
                 last.translation + options_.velocity_gain * (last.translation - before.translation));
}

RRTrackTracker::Hypothesis RRTrackTracker::Evaluate(const Frame& frame, const Rigid3d& initial,
                                                    const Segmentation& observed,
                                                    std::map<std::string, double>& module_ms,
                                                    const RefineSchedule& schedule) {
  Hypothesis hypothesis;
  TimingClock::time_point start = TimingClock::now();
  hypothesis.refined = refiner_.Refine(frame, initial, schedule);
  Charge(module_ms, "refine", start);
  start = TimingClock::now();
  hypothesis.render = mask_renderer_.Render(hypothesis.refined.cam_from_obj, frame.intrinsics);
  Charge(module_ms, "mask_render", start);
  hypothesis.agreement = Agreement(observed, hypothesis.render);
  return hypothesis;
}

std::optional<Rigid3d> RRTrackTracker::SnapProposal(const Frame& frame, const Segmentation& observed,
                                                    const Rigid3d& previous) const {
  const double surface_depth = MedianDepthInMask(frame.depth, observed.mask);
  // The mask centre and the median depth are those of the visible surface; the object's
  // origin sits behind it. Carry the offsets the previous pose shows between its projected
  // origin and its silhouette's box centre, and between its origin's depth and its surface's.
  // Without depth in the mask (out of the sensor's range), the depth follows the mask's scale.
  const MaskRender render = mask_renderer_.Render(previous, frame.intrinsics);
  Eigen::Vector2d centre = MaskBoxCentre(observed.mask);
  double depth = surface_depth + 0.5 * bounding_radius_;
  if (surface_depth <= 0.0) {
    if (render.empty() || observed.empty()) return std::nullopt;
    const double rendered_area = render.area / (render.scale * render.scale);
    depth = previous.translation.z() * std::sqrt(rendered_area / observed.area);
  } else if (!render.empty()) {
    const cv::Mat silhouette = FullResolutionMask(render, observed.mask.size());
    const Eigen::Vector3d origin_in_cam = previous.translation;
    if (origin_in_cam.z() > 0.0 && cv::countNonZero(silhouette) > 0) {
      centre += frame.intrinsics.Project(origin_in_cam) - MaskBoxCentre(silhouette);
      cv::Mat rendered_depth(observed.mask.size(), CV_32F, cv::Scalar(0));
      const cv::Rect crop = render.FullResolutionRoi() & cv::Rect(0, 0, rendered_depth.cols, rendered_depth.rows);
      cv::Mat grid_depth;
      cv::resize(render.depth, grid_depth, crop.size(), 0, 0, cv::INTER_NEAREST);
      grid_depth.copyTo(rendered_depth(crop));
      const double rendered_surface = MedianDepthInMask(rendered_depth, silhouette);
      if (rendered_surface > 0.0) depth = surface_depth + (origin_in_cam.z() - rendered_surface);
    }
  }
  const Eigen::Vector3d ray = frame.intrinsics.BackProject(centre, 1.0);
  return Rigid3d(previous.rotation, depth * ray);
}

void RRTrackTracker::WriteMemories(const Frame& frame, const Segmentation& observed,
                                   const Hypothesis& verified, TrackResult& result) {
  const double p = verified.agreement.precision, s = verified.agreement.support, h = observed.entropy;
  const Rigid3d& pose = verified.refined.cam_from_obj;
  bool write_long, write_short, write_bank;
  if (options_.use_memory_gates) {
    write_long = p > Threshold(precision_, options_.precision_long) &&
                 s > Threshold(support_, options_.support_long);
    write_short = p > Threshold(precision_, options_.precision_short) &&
                  h < Threshold(entropy_, options_.entropy_short, true);
    write_bank = p > Threshold(precision_, options_.precision_bank) &&
                 s > Threshold(support_, options_.support_bank);
  } else {
    write_long = write_short = write_bank = frame_index_ % options_.ungated_write_interval == 0;
  }
  TimingClock::time_point start = TimingClock::now();
  if (write_short) segmenter_->WriteShortTerm(frame, observed);
  if (write_long) {
    segmenter_->WriteLongTerm(frame, FullResolutionMask(verified.render, observed.mask.size()),
                              ViewDirectionInObj(pose, center_in_obj_));
  }
  Charge(result.module_ms, "memory", start);

  if (!options_.use_recovery) return;
  const bool probe = frame_index_ - last_probe_frame_ >= options_.similarity_probe_interval && write_bank;
  const bool anchor = frame_index_ - last_anchor_frame_ >= options_.bank_write_interval && write_bank;
  if (!probe && !anchor) return;
  start = TimingClock::now();
  const Descriptor descriptor = ComputeDescriptor(observed.mask, frame.depth, frame.intrinsics, options_.template_bank);
  if (descriptor.size() > 0) {
    if (probe) {
      // The retrieval similarity a correct, well-seen view reaches: each bank's own statistic.
      const std::vector<TemplateMatch> offline = offline_bank_->TopK(descriptor, 1);
      if (!offline.empty()) offline_similarity_.Update(offline.front().similarity);
      const std::vector<TemplateMatch> online = online_bank_.TopK(descriptor, 1);
      if (!online.empty()) online_similarity_.Update(online.front().similarity);
      last_probe_frame_ = frame_index_;
    }
    if (anchor) {
      const Eigen::Matrix3d compensation = ViewpointCompensation(frame.intrinsics, MaskBoxCentre(observed.mask));
      online_bank_.AddAnchor(descriptor, compensation.transpose() * pose.rotation);
      last_anchor_frame_ = frame_index_;
    }
  }
  if (anchor && detector_) AddDetectorView(frame, observed.mask, pose, &result);
  Charge(result.module_ms, "bank", start);
  result.signals["anchor_written"] = anchor;
}

TrackResult RRTrackTracker::Track(const Frame& frame) {
  ++frame_index_;
  double backbone_ms = -1.0;
  if (options_.backbone != "color_depth") {
    const TimingClock::time_point start = TimingClock::now();
    segmenter_->BeginFrame(frame);
    backbone_ms = MillisecondsSince(start);
  }
  const bool recovering = lost_ && options_.use_recovery;
  if (options_.use_flow_prior) {
    cv::cvtColor(frame.rgb, gray_, cv::COLOR_BGR2GRAY);
    silhouette_.release();
  }
  TrackResult result = recovering ? Recover(frame) : TrackLocally(frame);
  if (backbone_ms >= 0.0) result.module_ms["box_tracker"] = backbone_ms;
  if (!options_.use_flow_prior) return result;
  std::swap(previous_gray_, gray_);
  if (lost_ || (recovering && !result.cam_from_obj)) {
    previous_silhouette_.release();
  } else if (recovering) {  // accepted: the recovered pose's silhouette
    previous_silhouette_ = FullResolutionMask(mask_renderer_.Render(*result.cam_from_obj, frame.intrinsics),
                                              frame.rgb.size());
  } else {
    previous_silhouette_ = silhouette_;
  }
  return result;
}

TrackResult RRTrackTracker::TrackLocally(const Frame& frame) {
  TrackResult result;
  const Rigid3d previous = history_.back();
  Rigid3d predicted = Predict();
  if (options_.use_flow_prior && !previous_silhouette_.empty() && previous.translation.z() > 0.0 &&
      predicted.translation.z() > 0.0) {
    const TimingClock::time_point flow_start = TimingClock::now();
    const Eigen::Vector2d previous_px = frame.intrinsics.Project(previous.translation);
    const MaskMotion motion = flow_.Estimate(previous_gray_, gray_, previous_silhouette_,
                                             frame.intrinsics.Project(predicted.translation) - previous_px);
    if (motion.valid) {
      const Eigen::Vector2d origin_px = previous_px + motion.displacement_px;
      predicted.translation = frame.intrinsics.BackProject(origin_px, predicted.translation.z());
    }
    Charge(result.module_ms, "flow", flow_start);
    result.signals["flow_px"] = motion.valid ? motion.displacement_px.norm() : -1.0;
  }

  // 2D: propagate the mask around the predicted silhouette.
  TimingClock::time_point start = TimingClock::now();
  const MaskRender predicted_render = mask_renderer_.Render(predicted, frame.intrinsics);
  Charge(result.module_ms, "mask_render", start);
  const double motion_px =
      previous.translation.z() > 0.0 && predicted.translation.z() > 0.0
          ? (frame.intrinsics.Project(predicted.translation) - frame.intrinsics.Project(previous.translation)).norm()
          : 0.0;
  start = TimingClock::now();
  const Segmentation observed = segmenter_->Propagate(
      frame, predicted_render, ViewDirectionInObj(predicted, center_in_obj_),
      std::max(options_.min_search_margin_px, 1.5 * motion_px));
  Charge(result.module_ms, "segment", start);

  // 6D: refine from the prediction and verify against the mask.
  Hypothesis best = Evaluate(frame, predicted, observed, result.module_ms);
  // The 2D stream checks the 6D one: when the refinement explains the mask worse than the
  // unrefined prediction did, keep the prediction (no refinement beats a diverged one).
  const MaskAgreement predicted_agreement = Agreement(observed, predicted_render);
  bool refinement_rejected = false;
  if (predicted_agreement.precision > best.agreement.precision + options_.refinement_tolerance) {
    best.refined.cam_from_obj = predicted;
    best.refined.converged = false;
    best.render = predicted_render;
    best.agreement = predicted_agreement;
    refinement_rejected = true;
  }
  result.state = TrackState::kTracking;
  const double tau_track = Threshold(precision_, options_.precision_track);
  bool snapped = false;
  if (options_.use_snap && best.agreement.precision < tau_track && observed.area >= options_.snap_min_area_px) {
    start = TimingClock::now();
    const std::optional<Rigid3d> proposal = SnapProposal(frame, observed, previous);
    Charge(result.module_ms, "snap", start);
    if (proposal) {
      Hypothesis snap = Evaluate(frame, *proposal, observed, result.module_ms);
      if (snap.agreement.precision > best.agreement.precision) {
        best = std::move(snap);
        snapped = true;
        result.state = TrackState::kCorrecting;
      }
    }
  }
  const Rigid3d& pose = best.refined.cam_from_obj;
  const double p = best.agreement.precision, s = best.agreement.support;

  start = TimingClock::now();
  const RankScore rank = ranker_.Score(frame, best.render, refiner_.histograms(), observed.mask);
  Charge(result.module_ms, "rank", start);
  result.score = rank.score;

  // Loss and stagnation (Eq. 8-9), and the ranker's verdict (not in the paper).
  const bool implausible = rank.score < options_.lost_below_score;
  const double tau_floor = Threshold(precision_, options_.precision_floor);
  const bool floor_verdict = p < tau_floor && rank.score < options_.floor_loss_below_score;
  const bool lost = floor_verdict || observed.area < options_.lost_min_area_px || implausible;
  bool stagnant = false;
  if (static_cast<int>(history_.size()) > options_.stagnation_window) {
    const Rigid3d& old = history_[history_.size() - 1 - options_.stagnation_window];
    const double rotation = RotationAngle(pose.rotation, old.rotation) / (options_.stagnation_rotation_deg * M_PI / 180.0);
    const double translation = (pose.translation - old.translation).norm() /
                               (options_.stagnation_translation_diameters * diameter_);
    stagnant = std::max(rotation, translation) < 1.0 && p < Threshold(precision_, options_.precision_stagnation);
  }

  result.cam_from_obj = pose;
  loss_verdicts_ = lost ? loss_verdicts_ + 1 : 0;
  const bool loss_pending = lost && loss_verdicts_ < options_.loss_confirm_frames;
  if ((lost && !loss_pending) || stagnant) {
    loss_verdicts_ = 0;
    if (options_.use_recovery) {
      lost_ = true;
      result.state = TrackState::kLost;
      recovering_frames_ = 0;
      pending_.reset();
      pending_frames_ = 0;
      weak_pending_.reset();
      weak_frames_ = 0;
    }
  } else if (loss_pending) {
    // Not yet confirmed: the pose is reported, but nothing is learnt from this frame.
  } else {
    // A stable frame (no snap, no loss, P at least tau_track) feeds the statistics and,
    // through the gates, the memories.
    if (!snapped && p >= tau_track) {
      precision_.Update(p);
      support_.Update(s);
      entropy_.Update(observed.entropy);
      if (!best.render.empty()) {
        reference_area_px_ = best.render.area / (best.render.scale * best.render.scale);
        reference_depth_ = pose.translation.z();
      }
      if (observed.area > 0) {
        const cv::Rect box = cv::boundingRect(observed.mask);
        sightings_.push_back({frame_index_, MaskBoxCentre(observed.mask), std::sqrt(static_cast<double>(box.area()))});
        while (sightings_.size() > 2) sightings_.pop_front();
      }
    }
    WriteMemories(frame, observed, best, result);
    if (best.refined.converged) {
      start = TimingClock::now();
      refiner_.UpdateAppearance(frame, pose);
      Charge(result.module_ms, "appearance", start);
    }
  }
  history_.push_back(pose);
  while (static_cast<int>(history_.size()) > options_.stagnation_window + 1) history_.pop_front();
  if (options_.use_flow_prior) silhouette_ = FullResolutionMask(best.render, frame.rgb.size());
  result.signals.update({{"P", p},
                         {"S", s},
                         {"H", observed.entropy},
                         {"mask_area", observed.area},
                         {"tau_track", tau_track},
                         {"snapped", snapped},
                         {"lost", lost},
                         {"loss_pending", loss_pending},
                         {"implausible", implausible},
                         {"below_floor", p < tau_floor},
                         {"rank", RankCuesLog(rank, AsIs)},
                         {"stagnant", stagnant},
                         {"converged", best.refined.converged},
                         {"refinement_rejected", refinement_rejected},
                         {"rendered_area", best.render.area}});
  return result;
}

/// One frame's recovery work: the regions looked at and every hypothesis tried, in order.
struct RRTrackTracker::RecoveryAttempt {
  struct Region {
    cv::Rect box;              ///< bounding box of the region's mask, full-resolution pixels
    int area = 0;
    const char* source = "";   ///< "local" (propagated around the last pose) or "search"
    double similarity = -2.0;  ///< best bank similarity of its descriptor; -2: none computed
    bool selected = false;     ///< it got hypotheses
  };
  struct Tried {
    Hypothesis evaluated;
    RankScore rank;
    Rigid3d initial;
    int region = -1;
    const char* source = "";  ///< "local", "detect", "depth", "offline", "online", "fallback" or "turned"
    double similarity = -2.0;
    bool diverged = false;    ///< refinement ran off; not ranked, never accepted
    double identity = 0.0;    ///< the identity cue (RRTrackOptions::accept_min_identity)
    int supporters = 0;       ///< other hypotheses that agree with it after refinement
    Segmentation mask;        ///< the mask it was compared with (shares the region's pixels)
  };
  Segmentation local;
  std::vector<Segmentation> masks;  ///< the segmenter's whole-frame candidates
  std::vector<Region> regions;
  std::vector<Tried> hypotheses;
  int ranked = 0;  ///< hypotheses that did not diverge
};

/// A search region with its descriptor, ordered by its best similarity in either bank.
struct RRTrackTracker::CandidateRegion {
  const Segmentation* mask;
  Descriptor descriptor;
  double similarity;
  int region;  ///< index in RecoveryAttempt::regions
};

namespace {

double Rounded(double value) {
  if (!std::isfinite(value) || value == 0.0) return value;
  const double scale = std::pow(10.0, 5 - std::floor(std::log10(std::abs(value))));
  return std::round(value * scale) / scale;
}

/// [rx, ry, rz, tx, ty, tz]: rotation vector (radians) and translation (metres) of cam_from_obj,
/// to 6 significant digits.
nlohmann::json PoseLog(const Rigid3d& cam_from_obj) {
  const Eigen::AngleAxisd angle_axis(cam_from_obj.rotation);
  const Eigen::Vector3d rotation_vector = angle_axis.angle() * angle_axis.axis();
  nlohmann::json pose = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) pose.push_back(Rounded(rotation_vector[i]));
  for (int i = 0; i < 3; ++i) pose.push_back(Rounded(cam_from_obj.translation[i]));
  return pose;
}

nlohmann::json SimilarityLog(double similarity) {
  return similarity < -1.5 ? nlohmann::json(nullptr) : nlohmann::json(Rounded(similarity));
}

}  // namespace

void RRTrackTracker::Consider(const Frame& frame, const Rigid3d& initial, const Segmentation& mask, int region,
                              const char* source, double similarity, RecoveryAttempt& attempt,
                              TrackResult& result) {
  RecoveryAttempt::Tried tried;
  RefineSchedule schedule;
  schedule.max_final_iterations = options_.recovery_final_iterations;
  tried.evaluated = Evaluate(frame, initial, mask, result.module_ms, schedule);
  tried.initial = initial;
  tried.region = region;
  tried.source = source;
  tried.similarity = similarity;
  tried.mask = mask;
  attempt.hypotheses.push_back(std::move(tried));
  const int index = static_cast<int>(attempt.hypotheses.size()) - 1;
  attempt.hypotheses[index].diverged = Diverged(attempt, index);
  if (!attempt.hypotheses[index].diverged) RankLast(frame, attempt, result);
}

bool RRTrackTracker::Diverged(const RecoveryAttempt& attempt, int index) const {
  // A retrieval hypothesis whose refinement ran far from where the observation put the object
  // has diverged; it must not win by a lucky overlap.
  const RecoveryAttempt::Tried& tried = attempt.hypotheses[index];
  const double moved = (tried.evaluated.refined.cam_from_obj.translation - tried.initial.translation).norm();
  return std::string(tried.source) != "local" && moved > options_.max_recovery_shift_diameters * diameter_;
}

void RRTrackTracker::RankLast(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result) {
  Rank(frame, attempt, static_cast<int>(attempt.hypotheses.size()) - 1, result);
  ++attempt.ranked;
}

void RRTrackTracker::Rank(const Frame& frame, RecoveryAttempt& attempt, int index, TrackResult& result) {
  RecoveryAttempt::Tried& tried = attempt.hypotheses[index];
  const TimingClock::time_point start = TimingClock::now();
  tried.rank = ranker_.Score(frame, tried.evaluated.render, refiner_.histograms(), tried.mask.mask);
  Charge(result.module_ms, "rank", start);
  const TimingClock::time_point identity_start = TimingClock::now();
  const cv::Rect crop = RenderCrop(tried.evaluated.render, frame.rgb.size());
  if (!crop.empty()) {
    cv::Mat silhouette(crop.size(), CV_8U, cv::Scalar(0));
    UpsampleOnto(tried.evaluated.render, crop, silhouette);
    tried.identity = identity_.Similarity(HueSaturationHistogram(frame.rgb(crop), silhouette));
  }
  Charge(result.module_ms, "identity", identity_start);
}

std::vector<int> RRTrackTracker::BestRanked(const RecoveryAttempt& attempt, int count) {
  std::vector<int> ranked;
  for (size_t i = 0; i < attempt.hypotheses.size(); ++i) {
    if (!attempt.hypotheses[i].diverged) ranked.push_back(static_cast<int>(i));
  }
  const size_t best = std::min(ranked.size(), static_cast<size_t>(std::max(count, 0)));
  std::partial_sort(ranked.begin(), ranked.begin() + best, ranked.end(), [&](int a, int b) {
    const double sa = attempt.hypotheses[a].rank.score, sb = attempt.hypotheses[b].rank.score;
    return sa > sb || (sa == sb && a < b);
  });
  ranked.resize(best);
  return ranked;
}

// Finished hypotheses: every hypothesis was refined with recovery_final_iterations; the best
// ranked get the rest of the refiner's finest-level iterations, from where they stopped, and
// are ranked again against the same mask.
void RRTrackTracker::FinishHypotheses(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result) {
  const int full = refiner_.options().max_final_iterations;
  const int cut = options_.recovery_final_iterations;
  if (options_.finish_hypotheses <= 0 || cut < 0 || cut >= full) return;
  RefineSchedule rest;
  rest.finest_only = true;
  rest.max_final_iterations = full - cut - 1;  // the finest-only call's first iteration is one
  for (int index : BestRanked(attempt, options_.finish_hypotheses)) {
    RecoveryAttempt::Tried& tried = attempt.hypotheses[index];
    if (tried.evaluated.refined.converged) continue;
    const int iterations = tried.evaluated.refined.iterations;
    tried.evaluated = Evaluate(frame, tried.evaluated.refined.cam_from_obj, tried.mask, result.module_ms, rest);
    tried.evaluated.refined.iterations += iterations;
    tried.diverged = Diverged(attempt, index);
    if (tried.diverged) {
      --attempt.ranked;
    } else {
      Rank(frame, attempt, index, result);
    }
  }
}

// Turned hypotheses: a refined pose of a near-symmetric shape fits the depth and the silhouette as
// well turned by the symmetry, so the refiner cannot choose among the turns; the ranker's colour
// cue can. Each turn is rendered and ranked against its parent's mask, unrefined.
void RRTrackTracker::TryTurnedHypotheses(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result) {
  if (options_.turn_hypotheses <= 0 || turns_.empty()) return;
  for (int parent : BestRanked(attempt, options_.turn_hypotheses)) {
    // Copies: push_back below moves the hypotheses.
    const RefineResult refined = attempt.hypotheses[parent].evaluated.refined;
    const Segmentation mask = attempt.hypotheses[parent].mask;
    const int region = attempt.hypotheses[parent].region;
    const Rigid3d& pose = refined.cam_from_obj;
    const Eigen::Vector3d centre_in_cam = pose.rotation * box_center_in_obj_ + pose.translation;
    for (const Eigen::Matrix3d& turn : turns_) {
      RecoveryAttempt::Tried tried;
      tried.initial = pose;
      tried.evaluated.refined = refined;
      const Eigen::Matrix3d rotation = pose.rotation * turn;
      tried.evaluated.refined.cam_from_obj = Rigid3d(rotation, centre_in_cam - rotation * box_center_in_obj_);
      const TimingClock::time_point start = TimingClock::now();
      tried.evaluated.render = mask_renderer_.Render(tried.evaluated.refined.cam_from_obj, frame.intrinsics);
      Charge(result.module_ms, "mask_render", start);
      tried.evaluated.agreement = Agreement(mask, tried.evaluated.render);
      tried.region = region;
      tried.source = "turned";
      tried.mask = mask;
      attempt.hypotheses.push_back(std::move(tried));
      RankLast(frame, attempt, result);
    }
  }
}

// The local hypothesis: the mask propagated around the last pose before the loss, and that pose
// refined against it. A loss declared under a passing occlusion is taken back as soon as the
// pose explains the mask again (the classical note's occlusion coasting).
void RRTrackTracker::TryLocalHypothesis(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result) {
  const Rigid3d last = history_.back();
  TimingClock::time_point start = TimingClock::now();
  const MaskRender render = mask_renderer_.Render(last, frame.intrinsics);
  Charge(result.module_ms, "mask_render", start);
  if (render.empty()) return;
  start = TimingClock::now();
  attempt.local = segmenter_->Propagate(frame, render, ViewDirectionInObj(last, center_in_obj_),
                                        2.0 * options_.min_search_margin_px);
  Charge(result.module_ms, "segment", start);
  if (attempt.local.area < options_.lost_min_area_px) return;
  RecoveryAttempt::Region region;
  region.box = cv::boundingRect(attempt.local.mask);
  region.area = attempt.local.area;
  region.source = "local";
  region.selected = true;
  attempt.regions.push_back(region);
  Consider(frame, last, attempt.local, static_cast<int>(attempt.regions.size()) - 1, "local", -2.0, attempt, result);
}

// Dual-bank retrieval on the segmenter's whole-frame candidates. The segmenter orders its blobs
// by colour likelihood, which often ranks the target low; the descriptor's best similarity in
// either bank (a blob shaped like a view of the object) orders them instead, and the best
// recovery_masks of them get hypotheses.
std::vector<RRTrackTracker::CandidateRegion> RRTrackTracker::RankCandidateRegions(const Frame& frame,
                                                                                 RecoveryAttempt& attempt,
                                                                                 TrackResult& result) const {
  TimingClock::time_point start = TimingClock::now();
  attempt.masks = segmenter_->Search(frame, options_.search_candidates);
  Charge(result.module_ms, "search", start);
  std::vector<CandidateRegion> ranked;
  start = TimingClock::now();
  for (const Segmentation& mask : attempt.masks) {
    RecoveryAttempt::Region region;
    region.area = mask.area;
    region.source = "search";
    if (options_.log_recovery_hypotheses > 0) region.box = cv::boundingRect(mask.mask);
    Descriptor descriptor = ComputeDescriptor(mask.mask, frame.depth, frame.intrinsics, options_.template_bank);
    if (descriptor.size() > 0) {
      double similarity = -1.0;
      for (const TemplateMatch& match : offline_bank_->TopK(descriptor, 1)) similarity = std::max(similarity, match.similarity);
      for (const TemplateMatch& match : online_bank_.TopK(descriptor, 1)) similarity = std::max(similarity, match.similarity);
      region.similarity = similarity;
      ranked.push_back({&mask, std::move(descriptor), similarity, static_cast<int>(attempt.regions.size())});
    }
    attempt.regions.push_back(region);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const CandidateRegion& a, const CandidateRegion& b) { return a.similarity > b.similarity; });
  if (static_cast<int>(ranked.size()) > options_.recovery_masks) ranked.resize(options_.recovery_masks);
  for (const CandidateRegion& candidate : ranked) attempt.regions[candidate.region].selected = true;
  Charge(result.module_ms, "descriptor", start);
  return ranked;
}

void RRTrackTracker::TryRetrievalHypotheses(const Frame& frame, const CandidateRegion& region,
                                            RecoveryAttempt& attempt, TrackResult& result, bool allow_fallback) {
  const Segmentation& mask = *region.mask;
  const Descriptor& descriptor = region.descriptor;
  const double surface_depth = MedianDepthInMask(frame.depth, mask.mask);
  // The centre's depth: behind the median surface depth, or from the mask's scale against the
  // last well-tracked view when the mask has no depth (beyond the sensor's range).
  const double depth = surface_depth > 0.0
                           ? surface_depth + 0.5 * bounding_radius_
                           : reference_depth_ * std::sqrt(reference_area_px_ / std::max(1, mask.area));
  if (!(depth > 0.0)) return;
  // Each bank's top K, each held to its own threshold; the wider offline sweep when none passes
  // (our stand-in for the paper's spherical fallback).
  const TimingClock::time_point start = TimingClock::now();
  std::vector<std::pair<TemplateMatch, const char*>> candidates;
  const double offline_floor = Threshold(offline_similarity_, options_.similarity_offline);
  const double online_floor = Threshold(online_similarity_, options_.similarity_online);
  for (const TemplateMatch& match : offline_bank_->TopK(descriptor, options_.retrieval_k)) {
    if (match.similarity >= offline_floor) candidates.emplace_back(match, "offline");
  }
  for (const TemplateMatch& match : online_bank_.TopK(descriptor, options_.retrieval_k)) {
    if (match.similarity >= online_floor) candidates.emplace_back(match, "online");
  }
  if (candidates.empty() && allow_fallback) {
    for (const TemplateMatch& match : offline_bank_->TopK(descriptor, options_.fallback_k)) {
      candidates.emplace_back(match, "fallback");
    }
  }
  Charge(result.module_ms, "retrieval", start);

  const Eigen::Vector2d centre = MaskBoxCentre(mask.mask);
  const Eigen::Matrix3d compensation = ViewpointCompensation(frame.intrinsics, centre);
  const Eigen::Vector3d centre_in_cam = depth * frame.intrinsics.BackProject(centre, 1.0);
  for (const auto& [match, source] : candidates) {
    // The template rotation is that of an object whose centre is on the optical axis; turn it
    // onto the ray through the mask centre, and put the object's centre on that ray.
    const Eigen::Matrix3d rotation = compensation * match.rotation;
    Consider(frame, Rigid3d(rotation, centre_in_cam - rotation * center_in_obj_), mask, region.region, source,
             match.similarity, attempt, result);
  }
}

// Acceptance (Eq. 12): the best-ranked hypothesis that explains its mask (P* > tau_track) and,
// our additions, covers enough of it (S* > rho_accept: a pose whose render swallows the mask
// has P* = 1) and agrees with the depth it covers (a pose fitted to a blob of the wall explains
// the blob's outline, not its depth). Or, with consensus acceptance, a hypothesis enough others
// refined onto (RRTrackOptions::consensus_supporters), P* and depth waived; *by_consensus says
// whether the accepted one passed only that way.
int RRTrackTracker::Accept(const RecoveryAttempt& attempt, double tau_track, double rho_accept,
                           bool* by_consensus) const {
  int accepted = -1;
  bool consensus_accepted = false;
  for (size_t i = 0; i < attempt.hypotheses.size(); ++i) {
    const RecoveryAttempt::Tried& candidate = attempt.hypotheses[i];
    if (candidate.diverged) continue;
    const MaskAgreement& agreement = candidate.evaluated.agreement;
    const RankScore& rank = candidate.rank;
    const bool depth_agrees = rank.compared_pixels == 0 || rank.depth_inliers >= options_.accept_min_depth_inliers;
    const bool normal = agreement.precision > tau_track && agreement.support > rho_accept && depth_agrees &&
                        rank.score >= options_.accept_min_score && candidate.identity >= options_.accept_min_identity;
    const bool consensus = options_.consensus_supporters > 0 && candidate.supporters >= options_.consensus_supporters &&
                           agreement.support > rho_accept && rank.score >= options_.consensus_min_score &&
                           candidate.identity >= options_.consensus_min_identity;
    if ((normal || consensus) && (accepted < 0 || rank.score > attempt.hypotheses[accepted].rank.score)) {
      accepted = static_cast<int>(i);
      consensus_accepted = !normal;
    }
  }
  *by_consensus = consensus_accepted;
  return accepted;
}

// Each hypothesis' supporters: the others, not diverged, whose refined pose agrees with its own.
void RRTrackTracker::CountSupporters(RecoveryAttempt& attempt) const {
  for (RecoveryAttempt::Tried& tried : attempt.hypotheses) {
    tried.supporters = 0;
    if (tried.diverged) continue;
    for (const RecoveryAttempt::Tried& other : attempt.hypotheses) {
      if (&other != &tried && !other.diverged &&
          PosesAgree(tried.evaluated.refined.cam_from_obj, other.evaluated.refined.cam_from_obj, options_, diameter_)) {
        ++tried.supporters;
      }
    }
  }
}

nlohmann::json RRTrackTracker::RecoveryLog(const RecoveryAttempt& attempt, int accepted) const {
  nlohmann::json regions = nlohmann::json::array();
  for (const RecoveryAttempt::Region& region : attempt.regions) {
    regions.push_back({{"box", {region.box.x, region.box.y, region.box.width, region.box.height}},
                       {"area", region.area},
                       {"source", region.source},
                       {"similarity", SimilarityLog(region.similarity)},
                       {"selected", region.selected}});
  }
  // The first log_recovery_hypotheses hypotheses; the accepted one always.
  std::vector<int> logged;
  const int total = static_cast<int>(attempt.hypotheses.size());
  for (int i = 0; i < std::min(total, options_.log_recovery_hypotheses); ++i) logged.push_back(i);
  if (accepted >= static_cast<int>(logged.size()) && !logged.empty()) logged.back() = accepted;
  nlohmann::json hypotheses = nlohmann::json::array();
  for (int i : logged) {
    const RecoveryAttempt::Tried& tried = attempt.hypotheses[i];
    nlohmann::json entry = {{"region", tried.region},
                            {"source", tried.source},
                            {"similarity", SimilarityLog(tried.similarity)},
                            {"initial", PoseLog(tried.initial)},
                            {"refined", PoseLog(tried.evaluated.refined.cam_from_obj)},
                            {"iterations", tried.evaluated.refined.iterations},
                            {"diverged", tried.diverged},
                            {"P", Rounded(tried.evaluated.agreement.precision)},
                            {"S", Rounded(tried.evaluated.agreement.support)},
                            {"accepted", i == accepted}};
    if (options_.consensus_supporters > 0) entry["supporters"] = tried.supporters;
    if (!tried.diverged) {
      entry["score"] = Rounded(tried.rank.score);
      entry["identity"] = Rounded(tried.identity);
      entry["features"] = RankCuesLog(tried.rank, Rounded);
    }
    hypotheses.push_back(entry);
  }
  return {{"regions", regions}, {"hypotheses", hypotheses}, {"hypotheses_tried", total}};
}

void RRTrackTracker::AddDetectorView(const Frame& frame, const cv::Mat& mask, const Rigid3d& cam_from_obj,
                                     TrackResult* result) {
  if (cam_from_obj.translation.z() <= 0.0 || cv::countNonZero(mask) == 0) return;
  const TimingClock::time_point start = TimingClock::now();
  const ViewOutcome outcome = detector_->AddView(frame, mask, cam_from_obj);
  if (result) {
    Charge(result->module_ms, "detector_view", start);
    if (!outcome.added) result->signals["detector_view_refused"] = outcome.Reason();
  }
}

int RRTrackTracker::ConsiderDetection(const Frame& frame, const Detection& detection, int region_index,
                                     RecoveryAttempt& attempt, TrackResult& result) {
  const std::optional<Rigid3d> initial = detector_->PoseOf(detection, frame, 0.5 * bounding_radius_);
  if (!initial) return -1;
  return ConsiderAt(frame, *initial, region_index, "detect", detection.score, attempt, result);
}

int RRTrackTracker::ConsiderAt(const Frame& frame, const Rigid3d& initial, int region_index, const char* source,
                              double similarity, RecoveryAttempt& attempt, TrackResult& result) {
  TimingClock::time_point start = TimingClock::now();
  const MaskRender render = mask_renderer_.Render(initial, frame.intrinsics);
  Charge(result.module_ms, "mask_render", start);
  if (render.empty()) return -1;
  start = TimingClock::now();
  attempt.masks.push_back(segmenter_->Propagate(frame, render, ViewDirectionInObj(initial, center_in_obj_),
                                                2.0 * options_.min_search_margin_px));
  Charge(result.module_ms, "segment", start);
  const Segmentation& mask = attempt.masks.back();
  attempt.regions[region_index].area = mask.area;
  if (mask.area < options_.lost_min_area_px) return -1;
  Consider(frame, initial, mask, region_index, source, similarity, attempt, result);
  return static_cast<int>(attempt.masks.size()) - 1;
}

void RRTrackTracker::TryRetrievalOnMask(const Frame& frame, int mask_index, int region_index,
                                        RecoveryAttempt& attempt, TrackResult& result) {
  const TimingClock::time_point start = TimingClock::now();
  const Segmentation& mask = attempt.masks[mask_index];
  Descriptor descriptor = ComputeDescriptor(mask.mask, frame.depth, frame.intrinsics, options_.template_bank);
  Charge(result.module_ms, "descriptor", start);
  if (descriptor.size() > 0) {
    const CandidateRegion candidate{&mask, std::move(descriptor), -2.0, region_index};
    TryRetrievalHypotheses(frame, candidate, attempt, result, false);
  }
}

// Depth proposals: object-sized surfaces of the depth image, each searched by the detector
// (when it has views) and given the pose of the newest verified view moved onto it; the best
// proposal's mask also gets the dual-bank retrieval. They find the target wherever the sensor
// sees it, however far it moved while hidden.
void RRTrackTracker::TryDepthProposals(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result) {
  const Intrinsics& k = frame.intrinsics;
  TimingClock::time_point start = TimingClock::now();
  const std::vector<DepthProposal> proposals = ProposeFromDepth(frame.depth, k, diameter_, options_.depth_proposals);
  Charge(result.module_ms, "depth_proposals", start);
  result.signals["depth_proposals"] = proposals.size();
  const int first_region = static_cast<int>(attempt.regions.size());
  for (size_t i = 0; i < proposals.size(); ++i) {
    RecoveryAttempt::Region logged;
    logged.box = proposals[i].box;
    logged.area = proposals[i].pixels;
    logged.source = "depth";
    logged.selected = static_cast<int>(i) < options_.depth_proposal_regions;
    attempt.regions.push_back(logged);
  }
  // The newest verified view's rotation and depth offset (the first frame's when none).
  Eigen::Matrix3d centred_rotation = ViewpointCompensation(k, k.Project(history_.back().translation)).transpose() *
                                     history_.back().rotation;
  double offset = 0.5 * bounding_radius_;
  if (detector_ && detector_->view_count() > 0) {
    const PosedView& newest = detector_->views().back();
    centred_rotation = newest.centred_rotation;
    if (!std::isnan(newest.depth_offset)) offset = newest.depth_offset;
  }
  int retrieval_mask = -1, retrieval_region = -1;
  const cv::Rect image(0, 0, k.width, k.height);
  for (size_t i = 0; i < proposals.size() && static_cast<int>(i) < options_.depth_proposal_regions; ++i) {
    const DepthProposal& proposal = proposals[i];
    const int region_index = first_region + static_cast<int>(i);
    const double size = std::sqrt(static_cast<double>(proposal.box.area()));
    if (detector_ && detector_->view_count() > 0) {
      // The detector inside the proposal grown by half its size on each side.
      const int grow = static_cast<int>(std::ceil(0.5 * size));
      const cv::Rect region = cv::Rect(proposal.box.x - grow, proposal.box.y - grow, proposal.box.width + 2 * grow,
                                       proposal.box.height + 2 * grow) &
                              image;
      start = TimingClock::now();
      const std::vector<Detection> found = detector_->detector().Detect(frame.rgb, region, size);
      Charge(result.module_ms, "detect", start);
      if (!found.empty()) ConsiderDetection(frame, found.front(), region_index, attempt, result);
    }
    const Eigen::Vector2d centre(proposal.box.x + 0.5 * (proposal.box.width - 1.0),
                                 proposal.box.y + 0.5 * (proposal.box.height - 1.0));
    const Eigen::Matrix3d rotation = ViewpointCompensation(k, centre) * centred_rotation;
    const Eigen::Vector3d centre_in_cam = k.BackProject(centre, proposal.depth + offset);
    const int mask_index = ConsiderAt(frame, Rigid3d(rotation, centre_in_cam - rotation * center_in_obj_),
                                      region_index, "depth", -2.0, attempt, result);
    if (retrieval_mask < 0 && mask_index >= 0) {
      retrieval_mask = mask_index;
      retrieval_region = region_index;
    }
  }
  if (retrieval_mask >= 0) TryRetrievalOnMask(frame, retrieval_mask, retrieval_region, attempt, result);
}

void RRTrackTracker::TryDetections(const Frame& frame, RecoveryAttempt& attempt, TrackResult& result) {
  const Intrinsics& k = frame.intrinsics;
  const cv::Rect image(0, 0, k.width, k.height);
  // Where and how large the target should be: the last stable sighting moved on by the image
  // velocity before the loss.
  double size = std::sqrt(reference_area_px_);
  Eigen::Vector2d predicted = k.Project(history_.back().translation);
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  int elapsed = 1;
  if (!sightings_.empty()) {
    const Sighting& last = sightings_.back();
    size = last.size_px;
    elapsed = std::max(1, frame_index_ - last.frame);
    if (sightings_.size() >= 2) {
      const Sighting& before = sightings_[sightings_.size() - 2];
      const int gap = last.frame - before.frame;
      if (gap > 0 && gap <= 3) velocity = (last.centre - before.centre) / gap;
    }
    predicted = last.centre + velocity * elapsed;
  }
  size = std::max(size, 4.0);
  const double factor = detector_->detector().SearchFactor(size);
  const double half_budget = 0.5 * options_.detect_budget_px / (factor * factor);  // image pixels
  const double half = std::min(0.5 * options_.detect_region_sizes * size + 0.5 * velocity.norm() * elapsed +
                                   options_.min_search_margin_px,
                               0.5 * std::sqrt(half_budget));
  const cv::Rect region = cv::Rect(static_cast<int>(std::floor(predicted.x() - half)),
                                   static_cast<int>(std::floor(predicted.y() - half)),
                                   static_cast<int>(std::ceil(2.0 * half)), static_cast<int>(std::ceil(2.0 * half))) &
                          image;
  TimingClock::time_point start = TimingClock::now();
  std::vector<Detection> found;
  if (region.area() > 0) found = detector_->detector().Detect(frame.rgb, region, size);
  int strips = 0, strip = -1;
  if (options_.full_frame_search) {
    // One tile of the whole frame per frame, tiles overlapping by two object sizes, each within
    // the other half of the budget.
    const int overlap = static_cast<int>(std::ceil(2.0 * size));
    const int side = std::max(overlap + 1, static_cast<int>(std::sqrt(half_budget)) - 2 * overlap);
    const int columns = (k.width + side - 1) / side, rows = (k.height + side - 1) / side;
    strips = columns * rows;
    strip = (recovering_frames_ - 1) % strips;
    const int column = strip % columns, row = strip / columns;
    const cv::Rect tile = cv::Rect(column * side - overlap, row * side - overlap, side + 2 * overlap, side + 2 * overlap) & image;
    for (const Detection& detection : detector_->detector().Detect(frame.rgb, tile, size)) found.push_back(detection);
  }
  std::stable_sort(found.begin(), found.end(), [](const Detection& a, const Detection& b) { return a.score > b.score; });
  found = SuppressOverlaps(found, options_.detector.nms_iou, options_.detector.max_detections);
  Charge(result.module_ms, "detect", start);
  result.signals["detector"] = {{"region", {region.x, region.y, region.width, region.height}},
                                {"expected_size", size},
                                {"factor", factor},
                                {"tile", strip},
                                {"tiles", strips},
                                {"detections", found.size()}};

  for (size_t i = 0; i < found.size(); ++i) {
    const Detection& detection = found[i];
    RecoveryAttempt::Region logged;
    logged.box = cv::Rect(cv::Rect2d(std::round(detection.box.x), std::round(detection.box.y),
                                     std::round(detection.box.width), std::round(detection.box.height)));
    logged.source = "detect";
    logged.similarity = detection.score;
    logged.selected = static_cast<int>(i) < options_.detect_hypotheses;
    attempt.regions.push_back(logged);
  }
  const int first_region = static_cast<int>(attempt.regions.size() - found.size());
  int retrieval_mask = -1, retrieval_region = -1;
  for (size_t i = 0; i < found.size() && static_cast<int>(i) < options_.detect_hypotheses; ++i) {
    const int region_index = first_region + static_cast<int>(i);
    const int mask_index = ConsiderDetection(frame, found[i], region_index, attempt, result);
    if (options_.detect_retrieval && retrieval_mask < 0 && mask_index >= 0) {
      retrieval_mask = mask_index;
      retrieval_region = region_index;
    }
  }
  // The dual-bank retrieval on the best detection's mask: rotations the views do not hold.
  if (retrieval_mask >= 0) TryRetrievalOnMask(frame, retrieval_mask, retrieval_region, attempt, result);
}

TrackResult RRTrackTracker::Recover(const Frame& frame) {
  TrackResult result;
  const double tau_track = Threshold(precision_, options_.precision_track);
  const double rho_accept = Threshold(support_, options_.support_accept);
  RecoveryAttempt attempt;
  ++recovering_frames_;
  if (options_.local_hypothesis) TryLocalHypothesis(frame, attempt, result);
  // Depth proposals and the detector first; the segmenter's blob search and retrieval when they
  // find nothing (no depth or view yet, or nothing like the target's present aspect).
  const bool detector_used = detector_ && detector_->view_count() > 0;
  const size_t regions_before = attempt.regions.size();
  const bool depth_used = options_.use_depth_proposals && !frame.depth.empty();
  if (depth_used) TryDepthProposals(frame, attempt, result);
  if (detector_used) TryDetections(frame, attempt, result);
  if (!(detector_used || depth_used) || (attempt.regions.size() == regions_before &&
                         (recovering_frames_ - 1) % options_.detect_fallback_interval == 0)) {
    for (const CandidateRegion& region : RankCandidateRegions(frame, attempt, result)) {
      TryRetrievalHypotheses(frame, region, attempt, result);
    }
  }
  FinishHypotheses(frame, attempt, result);
  TryTurnedHypotheses(frame, attempt, result);
  if (options_.consensus_supporters > 0) CountSupporters(attempt);
  bool by_consensus = false;
  int accepted = Accept(attempt, tau_track, rho_accept, &by_consensus);
  if (by_consensus) result.signals["consensus"] = true;
  // A detection becomes the pose at once on strong evidence (or by consensus), otherwise once
  // confirm_frames consecutive frames accept agreeing poses; until then the frame reports no pose.
  if (accepted >= 0 && (detector_used || depth_used) && std::string(attempt.hypotheses[accepted].source) != "local") {
    const RecoveryAttempt::Tried& tried = attempt.hypotheses[accepted];
    const bool strong = by_consensus ||
                        (tried.evaluated.agreement.precision > tau_track + options_.strong_margin &&
                         tried.evaluated.agreement.support > rho_accept + options_.strong_margin &&
                         tried.rank.compared_pixels > 0 && tried.rank.depth_inliers >= options_.strong_depth_inliers);
    const Rigid3d& pose = tried.evaluated.refined.cam_from_obj;
    const bool agrees = pending_ && PosesAgree(pose, *pending_, options_, diameter_);
    pending_frames_ = agrees ? pending_frames_ + 1 : 1;
    pending_ = pose;
    result.signals["strong"] = strong;
    result.signals["confirmations"] = pending_frames_;
    if (!strong && pending_frames_ < options_.confirm_frames) accepted = -1;
  } else if (accepted < 0) {
    pending_.reset();
    pending_frames_ = 0;
  }
  bool weak = false;
  if (accepted < 0 && options_.weak_accept_min_score > 0.0) {
    // The weak candidate that agrees with the last frame's (the best scored), else the best.
    int best = -1, best_agreeing = -1;
    for (size_t i = 0; i < attempt.hypotheses.size(); ++i) {
      const RecoveryAttempt::Tried& candidate = attempt.hypotheses[i];
      if (candidate.diverged || candidate.evaluated.agreement.precision <= tau_track ||
          candidate.evaluated.agreement.support <= rho_accept || candidate.rank.score < options_.weak_accept_min_score ||
          candidate.identity < options_.accept_min_identity) {
        continue;
      }
      const double score = candidate.rank.score;
      if (best < 0 || score > attempt.hypotheses[best].rank.score) best = static_cast<int>(i);
      if (weak_pending_ && PosesAgree(candidate.evaluated.refined.cam_from_obj, *weak_pending_, options_, diameter_) &&
          (best_agreeing < 0 || score > attempt.hypotheses[best_agreeing].rank.score)) {
        best_agreeing = static_cast<int>(i);
      }
    }
    const int chosen = best_agreeing >= 0 ? best_agreeing : best;
    weak_frames_ = best_agreeing >= 0 ? weak_frames_ + 1 : (best >= 0 ? 1 : 0);
    if (chosen >= 0) {
      weak_pending_ = attempt.hypotheses[chosen].evaluated.refined.cam_from_obj;
    } else {
      weak_pending_.reset();
    }
    result.signals["weak_confirmations"] = weak_frames_;
    if (weak_frames_ >= options_.weak_confirm_frames) {
      accepted = chosen;
      weak = true;
    }
  }
  if (accepted >= 0) {
    weak_pending_.reset();
    weak_frames_ = 0;
  }
  int top = -1;
  for (size_t i = 0; i < attempt.hypotheses.size(); ++i) {
    if (attempt.hypotheses[i].diverged) continue;
    if (top < 0 || attempt.hypotheses[i].rank.score > attempt.hypotheses[top].rank.score) top = static_cast<int>(i);
  }

  result.state = attempt.ranked == 0 ? TrackState::kLost : TrackState::kRecovering;
  result.signals.update({{"candidate_masks", attempt.masks.size()}, {"hypotheses", attempt.ranked},
                         {"tau_track", tau_track}, {"rho_accept", rho_accept}, {"accepted", accepted >= 0}});
  if (weak) result.signals["weak"] = true;
  const int reported = accepted >= 0 ? accepted : top;
  if (reported >= 0) {
    const RecoveryAttempt::Tried& tried = attempt.hypotheses[reported];
    result.signals["P_star"] = tried.evaluated.agreement.precision;
    result.signals["S_star"] = tried.evaluated.agreement.support;
    result.score = tried.rank.score;
    result.signals["depth_inliers_star"] = tried.rank.depth_inliers;
  }
  if (options_.log_recovery_hypotheses > 0) result.signals["recovery"] = RecoveryLog(attempt, accepted);
  if (accepted >= 0) {
    const Rigid3d& pose = attempt.hypotheses[accepted].evaluated.refined.cam_from_obj;
    lost_ = false;
    history_.clear();
    history_.push_back(pose);
    result.cam_from_obj = pose;
  }
  return result;
}

}  // namespace rrbench
