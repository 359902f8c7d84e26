#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/core/intrinsics.h"

namespace rrbench {

/// Options of ProposeFromDepth. Lengths in metres; extents in object diameters.
struct DepthProposalOptions {
  int cell_px = 2;  ///< the depth is searched on cells of cell_px x cell_px pixels (nearest surface)
  /// Two neighbouring cells belong to one surface when their depths differ by at most
  /// max(join_absolute_m, join_relative * depth).
  double join_absolute_m = 0.02;
  double join_relative = 0.03;
  /// The dominant plane (a floor, a table) is found by RANSAC and its cells removed, so that
  /// what stands on it comes apart from it; a plane is removed only when it holds at least
  /// plane_min_share of the cells with depth. Inliers within max(plane_inlier_m,
  /// plane_inlier_relative * depth) of it.
  int plane_iterations = 80;
  double plane_inlier_m = 0.02;
  double plane_inlier_relative = 0.01;
  double plane_min_share = 0.15;
  /// A surface is proposed when the diagonal of its box, measured at its median depth, is
  /// within [min_extent, max_extent] object diameters (a whole object's box diagonal is about
  /// 0.6-1 diameters; a partly seen one smaller).
  double min_extent = 0.2;
  double max_extent = 1.3;
  int min_cells = 4;        ///< smaller surfaces are noise
  int max_proposals = 8;    ///< best first (extent closest to typical_extent)
  double typical_extent = 0.8;
  uint64_t seed = 1;        ///< RANSAC's samples (the same depth gives the same proposals)

  /// Throws InputError naming `source` for values out of range.
  void Check(const std::string& source = "depth_proposals") const;
  nlohmann::json ToJson() const;
  /// Defaults overridden by the members of `json`; unknown keys and bad values throw InputError.
  static DepthProposalOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// A surface of the depth image whose size at its depth is that of the object.
struct DepthProposal {
  cv::Rect box;        ///< full-resolution pixels, inside the image
  cv::Mat mask;        ///< CV_8U of box's size, 255 on the surface's pixels
  int pixels = 0;      ///< full-resolution pixels with depth in the surface
  double depth = 0.0;  ///< median depth, metres
  double extent = 0.0; ///< box diagonal at that depth, object diameters
};

/// Object-sized surfaces of a depth image (CV_32F metres, 0 = none): the depth cut into
/// surfaces at depth discontinuities after the dominant plane is removed, each kept when its
/// metric size fits an object of `diameter` metres; best first. Empty without depth. A
/// stand-in for depth-foreground proposals of learned detectors (docs/tracker.md).
std::vector<DepthProposal> ProposeFromDepth(const cv::Mat& depth, const Intrinsics& intrinsics, double diameter,
                                            const DepthProposalOptions& options = {});

}  // namespace rrbench
