#pragma once

// The depth term's closest-point search (PoseRefiner): of a window of depth samples around a
// projected model point, the observed point nearest in 3D.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "dataset/core/intrinsics.h"

namespace rrbench {

/// The most rows or columns a closest-point window has (the refiner's 15 x 15).
constexpr int kMaxDepthWindowSide = 15;

/// A closest-point window's samples: the grid rows x columns of pixel coordinates, each
/// strictly increasing and inside the depth image, in scan order (rows top to bottom, then
/// columns left to right); rows[centre_row] and columns[centre_column] are the projection's.
/// At most kMaxDepthWindowSide columns.
struct DepthWindowGrid {
  const int* rows = nullptr;
  int row_count = 0;
  int centre_row = 0;
  const int* columns = nullptr;
  int column_count = 0;
  int centre_column = 0;
};

/// The observed point (camera frame, metres, back-projected from CV_32F `depth`, 0 meaning no
/// depth) nearest in 3D to `point_in_cam` among the grid's samples with depth, if one is nearer
/// than `window`; of equally near samples the first in scan order: the answer of scanning every
/// sample. Rows and columns are visited from the projection outwards instead, and a side of the
/// window stops where no depth within the best distance so far could bring a sample nearer (a
/// bound across the viewing ray, with a nanometre of slack for rounding), so a window with a
/// surface near the point costs a few of its samples.
std::optional<Eigen::Vector3d> ClosestObservedPoint(const cv::Mat& depth, const Intrinsics& k,
                                                    const Eigen::Vector3d& point_in_cam, double window,
                                                    const DepthWindowGrid& grid);

}  // namespace rrbench
