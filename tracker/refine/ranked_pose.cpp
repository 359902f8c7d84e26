#include "tracker/refine/ranked_pose.h"

#include "tracker/core/module_timing.h"

namespace rrbench {

RankedPose RefineAndRank(const PoseRefiner& refiner, const MaskRenderer& mask_renderer, const Ranker& ranker,
                         const Frame& frame, const Rigid3d& initial, std::map<std::string, double>& module_ms) {
  RankedPose ranked;
  TimingClock::time_point start = TimingClock::now();
  ranked.refined = refiner.Refine(frame, initial);
  Charge(module_ms, "refine", start);
  start = TimingClock::now();
  ranked.render = mask_renderer.Render(ranked.refined.cam_from_obj, frame.intrinsics);
  Charge(module_ms, "mask_render", start);
  start = TimingClock::now();
  ranked.rank = ranker.Score(frame, ranked.render, refiner.histograms());
  Charge(module_ms, "rank", start);
  return ranked;
}

}  // namespace rrbench
