#include "tracker/baselines/poseonly_tracker.h"


#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "tracker/core/module_timing.h"

namespace rrbench {

void PoseOnlyOptions::Check(const std::string& source) const {
  viewpoint_model.Check(source + ".viewpoint_model");
  refiner.Check(source + ".refiner");
  mask_renderer.Check(source + ".mask_renderer");
  ranker.Check(source + ".ranker");
}

nlohmann::json PoseOnlyOptions::ToJson() const {
  return {{"viewpoint_model", viewpoint_model.ToJson()},
          {"refiner", refiner.ToJson()},
          {"mask_renderer", mask_renderer.ToJson()},
          {"ranker", ranker.ToJson()},
          {"update_appearance", update_appearance}};
}

PoseOnlyOptions PoseOnlyOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectUnknownKeys({"viewpoint_model", "refiner", "mask_renderer", "ranker", "update_appearance"});
  PoseOnlyOptions options;
  reader.ReadOptions("viewpoint_model", options.viewpoint_model);
  reader.ReadOptions("refiner", options.refiner);
  reader.ReadOptions("mask_renderer", options.mask_renderer);
  reader.ReadOptions("ranker", options.ranker);
  if (reader.Has("update_appearance")) options.update_appearance = reader["update_appearance"].Bool();
  options.Check(source);
  return options;
}

PoseOnlyTracker::PoseOnlyTracker(const ObjectModel& object, const TrackerInit& init,
                                 const PoseOnlyOptions& options,
                                 std::shared_ptr<const ViewpointModel> viewpoint_model)
    : options_(options),
      refiner_(std::move(viewpoint_model), object.info.diameter, options.refiner),
      mask_renderer_(object.mesh, options.mask_renderer),
      ranker_(object.info.diameter > 0.0 ? object.info.diameter : ComputeModelInfo(object.mesh).diameter,
              options.ranker),
      cam_from_obj_(init.cam_from_obj) {
  refiner_.InitializeAppearance(init.frame, init.visible_mask);
}

TrackResult PoseOnlyTracker::Track(const Frame& frame) {
  TrackResult result;
  TimingClock::time_point start = TimingClock::now();
  const RefineResult refined = refiner_.Refine(frame, cam_from_obj_);
  result.module_ms["refine"] = MillisecondsSince(start);
  cam_from_obj_ = refined.cam_from_obj;

  if (options_.update_appearance && refined.converged) {
    start = TimingClock::now();
    refiner_.UpdateAppearance(frame, cam_from_obj_);
    result.module_ms["appearance"] = MillisecondsSince(start);
  }

  start = TimingClock::now();
  const MaskRender render = mask_renderer_.Render(cam_from_obj_, frame.intrinsics);
  result.module_ms["mask_render"] = MillisecondsSince(start);
  start = TimingClock::now();
  const RankScore rank = ranker_.Score(frame, render, refiner_.histograms());
  result.module_ms["rank"] = MillisecondsSince(start);

  result.cam_from_obj = cam_from_obj_;
  result.state = TrackState::kTracking;
  result.score = rank.score;
  result.signals = {{"converged", refined.converged},
                    {"iterations", refined.iterations},
                    {"region_lines", refined.region_lines},
                    {"depth_points", refined.depth_points},
                    {"depth_rms_m", refined.depth_rms_m},
                    {"depth_inlier_fraction", refined.depth_inlier_fraction},
                    {"rank_depth_inliers", rank.depth_inliers},
                    {"rank_free_space", rank.free_space},
                    {"rank_silhouette", rank.silhouette},
                    {"rank_color", rank.color},
                    {"rendered_area", render.area}};
  return result;
}

}  // namespace rrbench
