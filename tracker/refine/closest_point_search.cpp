#include "tracker/refine/closest_point_search.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace rrbench {
namespace {

/// How far across the viewing ray, at best, a sample of an image row (or column) with
/// normalised coordinate a lies from a point whose lateral coordinate is p, at any depth in
/// [z_near, z_far]: the lower bound of |a z - p|, signed as a z - p (positive: the row lies
/// beyond the point; 0: the range crosses it).
double SignedLateralBound(double a, double z_near, double z_far, double p) {
  const double near = a * z_near - p, far = a * z_far - p;
  if (near > 0.0 && far > 0.0) return std::min(near, far);
  if (near < 0.0 && far < 0.0) return std::max(near, far);
  return 0.0;
}

}  // namespace

std::optional<Eigen::Vector3d> ClosestObservedPoint(const cv::Mat& depth, const Intrinsics& k,
                                                    const Eigen::Vector3d& point_in_cam, double window,
                                                    const DepthWindowGrid& grid) {
  const int* rows = grid.rows;
  const int* columns = grid.columns;
  const int row_count = grid.row_count, column_count = std::min(grid.column_count, kMaxDepthWindowSide);
  const int centre_row = grid.centre_row, centre_column = grid.centre_column;
  constexpr double kSlack = 1e-9;  // metres; rounding errors here are about 1e-15 m
  double best_distance = window * window;
  int best_index = -1, best_x = 0, best_y = 0;
  double best_z = 0.0;
  double reach = 0.0, z_near = 0.0, z_far = 0.0;
  std::array<double, kMaxDepthWindowSide> normalised_columns;
  for (int c = 0; c < column_count; ++c) normalised_columns[c] = (columns[c] - k.cx) / k.fx;
  auto update_reach = [&] {
    reach = std::sqrt(best_distance) + kSlack;
    z_near = std::max(point_in_cam.z() - reach, 0.0);
    z_far = point_in_cam.z() + reach;
  };
  // The sample at (r, c): taken when nearer, or as near and earlier in scan order. The signed
  // bound of its column, to stop that side of the row.
  auto visit = [&](int r, int y, const float* depth_row, int c) {
    const int x = columns[c];
    const double z = depth_row[x];
    if (z <= 0.0) return 0.0;
    const double bound = SignedLateralBound(normalised_columns[c], z_near, z_far, point_in_cam.x());
    if (std::abs(bound) > reach) return bound;
    // Squared distance, its terms tested as they come: a sum of non-negative terms rounds to
    // no less than any of them, so a sample is skipped only when the whole sum could not win
    // (most samples are background at another range).
    const double oz = z - point_in_cam.z();
    const double oz2 = oz * oz;
    if (oz2 > best_distance) return 0.0;
    const double ox = (x - k.cx) * z / k.fx - point_in_cam.x();
    const double oxz2 = ox * ox + oz2;
    if (oxz2 > best_distance) return 0.0;
    const double oy = (y - k.cy) * z / k.fy - point_in_cam.y();
    const double distance = ox * ox + oy * oy + oz2;
    const int index = r * column_count + c;
    if (distance < best_distance || (best_index >= 0 && distance == best_distance && index < best_index)) {
      best_distance = distance;
      best_index = index;
      best_x = x;
      best_y = y;
      best_z = z;
      update_reach();
    }
    return 0.0;
  };
  // Returns the row's signed bound, to stop that side of the window.
  auto scan_row = [&](int r) {
    const int y = rows[r];
    const double bound = SignedLateralBound((y - k.cy) / k.fy, z_near, z_far, point_in_cam.y());
    if (std::abs(bound) > reach) return bound;
    const float* depth_row = depth.ptr<float>(y);
    visit(r, y, depth_row, centre_column);
    bool right = true, left = true;
    for (int step = 1; right || left; ++step) {
      if (right) right = centre_column + step < column_count && visit(r, y, depth_row, centre_column + step) <= reach;
      if (left) left = centre_column - step >= 0 && visit(r, y, depth_row, centre_column - step) >= -reach;
    }
    return 0.0;
  };
  update_reach();
  scan_row(centre_row);
  bool down = true, up = true;
  for (int step = 1; down || up; ++step) {
    if (down) down = centre_row + step < row_count && scan_row(centre_row + step) <= reach;
    if (up) up = centre_row - step >= 0 && scan_row(centre_row - step) >= -reach;
  }
  if (best_index < 0) return std::nullopt;
  return k.BackProject(Eigen::Vector2d(best_x, best_y), best_z);
}


}  // namespace rrbench
