#pragma once

#include <map>
#include <string>

#include "dataset/core/frame.h"
#include "dataset/core/rigid3.h"
#include "tracker/refine/mask_renderer.h"
#include "tracker/refine/pose_refiner.h"
#include "tracker/refine/ranker.h"

namespace rrbench {

/// A pose hypothesis refined, its silhouette rendered and ranked: what the baselines compare
/// their candidates by.
struct RankedPose {
  RefineResult refined;
  MaskRender render;
  RankScore rank;
};

/// Refines `initial` in `frame`, renders the refined pose and ranks it against the frame (no
/// observed mask: the ranker's colour posterior stands in), adding each step's milliseconds to
/// `module_ms` under "refine", "mask_render" and "rank".
RankedPose RefineAndRank(const PoseRefiner& refiner, const MaskRenderer& mask_renderer, const Ranker& ranker,
                         const Frame& frame, const Rigid3d& initial, std::map<std::string, double>& module_ms);

}  // namespace rrbench
