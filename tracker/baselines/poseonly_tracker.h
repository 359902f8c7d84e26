#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tracker/refine/mask_renderer.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/refine/ranker.h"
#include "tracker/core/tracker.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench {

/// Options of the pose-only baseline (FoundationPose's tracking mode).
struct PoseOnlyOptions {
  ViewpointModelOptions viewpoint_model;
  PoseRefinerOptions refiner;
  MaskRendererOptions mask_renderer;
  RankerOptions ranker;
  bool update_appearance = true;  ///< blend the colour model at each refined pose (ICG)
  void Check(const std::string& source = "poseonly") const;
  nlohmann::json ToJson() const;
  static PoseOnlyOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// The pose-only tracker: refines from the previous pose every frame, with no loss detection
/// and no re-initialisation; it always outputs a pose (state kTracking) and a ranker score.
class PoseOnlyTracker : public Tracker {
 public:
  /// `viewpoint_model` must have been built for `object.mesh` (see TrackerFactory).
  PoseOnlyTracker(const ObjectModel& object, const TrackerInit& init, const PoseOnlyOptions& options,
                  std::shared_ptr<const ViewpointModel> viewpoint_model);

  std::string name() const override { return "poseonly"; }
  TrackResult Track(const Frame& frame) override;

 private:
  PoseOnlyOptions options_;
  PoseRefiner refiner_;
  MaskRenderer mask_renderer_;
  Ranker ranker_;
  Rigid3d cam_from_obj_;
};

}  // namespace rrbench
