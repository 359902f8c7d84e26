#pragma once

#include <array>
#include <nlohmann/json.hpp>

namespace rrbench {

/// One entry of scene_gt_info.json, as bop_toolkit's calc_gt_info defines it. Boxes are
/// [x, y, width, height] in pixels; (-1, -1, -1, -1) when empty. The renderer computes it
/// (dataset/render), scene_gt_info.json stores it (dataset/bop).
struct GtInfo {
  std::array<int, 4> bbox_obj = {-1, -1, -1, -1};
  std::array<int, 4> bbox_visib = {-1, -1, -1, -1};
  int px_count_all = 0;    ///< pixels of the object alone, on bop_toolkit's canvas three times the
                           ///< image (so a silhouette cut by the image border counts whole)
  int px_count_valid = 0;  ///< of the object-alone pixels inside the image, those with measured depth
  int px_count_visib = 0;  ///< pixels where the object is visible
  double visib_fract = 0.0;
  nlohmann::json extra = nlohmann::json::object();
};

}  // namespace rrbench
