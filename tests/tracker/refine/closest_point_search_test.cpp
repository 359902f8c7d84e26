#include "tracker/refine/closest_point_search.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "dataset/core/random.h"

namespace rrbench {
namespace {

/// 80 x 60 pixels: small enough to fill a new depth image per trial.
Intrinsics SmallIntrinsics() { return Intrinsics{120.0, 118.0, 40.0, 30.0, 80, 60}; }

/// The plain scan the search must agree with: every sample in scan order, the first nearer
/// than everything before it (and than the window) kept.
std::optional<Eigen::Vector3d> ScanEverySample(const cv::Mat& depth, const Intrinsics& k,
                                               const Eigen::Vector3d& point, double window,
                                               const std::vector<int>& rows, const std::vector<int>& columns) {
  double best = window * window;
  std::optional<Eigen::Vector3d> closest;
  for (const int y : rows) {
    for (const int x : columns) {
      const double z = depth.at<float>(y, x);
      if (z <= 0.0) continue;
      const Eigen::Vector3d observed = k.BackProject(Eigen::Vector2d(x, y), z);
      const double distance = (observed - point).squaredNorm();
      if (distance < best) {
        best = distance;
        closest = observed;
      }
    }
  }
  return closest;
}

/// Pixel coordinates around `centre` with `steps` samples each side `stride` apart, inside
/// [0, size): the refiner's window layout.
std::vector<int> Axis(int centre, int steps, double stride, int size, int* centre_index) {
  std::vector<int> axis;
  for (int d = -steps; d <= steps; ++d) {
    const int coordinate = static_cast<int>(std::floor(centre + d * stride + 0.5));
    if (d == 0) *centre_index = static_cast<int>(axis.size());
    if (coordinate >= 0 && coordinate < size) axis.push_back(coordinate);
  }
  return axis;
}

}  // namespace

// The search skips rows and columns by a bound; it must still give exactly the plain scan's
// point, on surfaces with holes, background at other ranges and noise, in windows clipped by
// the image border.
TEST_CASE("ClosestObservedPoint finds exactly the point a scan of every sample finds", "[closest_point_search]") {
  const Intrinsics k = SmallIntrinsics();
  Rng rng(5);
  int found = 0, compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // A tilted plane at 0.5-4 m with noise, a nearer box over part of it, and holes.
    const double z0 = rng.Uniform(0.5, 4.0), tilt_x = rng.Uniform(-0.3, 0.3), tilt_y = rng.Uniform(-0.3, 0.3);
    const double noise = rng.Uniform(0.0, 0.03), holes = rng.Uniform(0.0, 0.6);
    cv::Mat depth(k.height, k.width, CV_32F);
    const int box_x = static_cast<int>(rng.Uniform(0.0, k.width)), box_y = static_cast<int>(rng.Uniform(0.0, k.height));
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x) {
        double z = z0 + tilt_x * (x - k.cx) / k.fx * z0 + tilt_y * (y - k.cy) / k.fy * z0 + rng.Normal(0.0, noise);
        if (std::abs(x - box_x) < 8 && std::abs(y - box_y) < 6) z -= 0.3;
        depth.at<float>(y, x) = rng.Uniform(0.0, 1.0) < holes ? 0.0f : static_cast<float>(z);
      }
    }
    const int cx = static_cast<int>(rng.Uniform(0.0, k.width)), cy = static_cast<int>(rng.Uniform(0.0, k.height));
    const double z = z0 + rng.Uniform(-0.1, 0.1);
    const Eigen::Vector3d point = k.BackProject(Eigen::Vector2d(cx + rng.Uniform(-0.5, 0.5), cy + rng.Uniform(-0.5, 0.5)), z);
    const int steps = static_cast<int>(rng.Uniform(0.0, 7.999));
    const double stride = rng.Uniform(1.0, 3.0);
    const double window = rng.Uniform(0.005, 0.3);
    DepthWindowGrid grid;
    const std::vector<int> rows = Axis(cy, steps, stride, k.height, &grid.centre_row);
    const std::vector<int> columns = Axis(cx, steps, stride, k.width, &grid.centre_column);
    grid.rows = rows.data();
    grid.row_count = static_cast<int>(rows.size());
    grid.columns = columns.data();
    grid.column_count = static_cast<int>(columns.size());
    const std::optional<Eigen::Vector3d> searched = ClosestObservedPoint(depth, k, point, window, grid);
    const std::optional<Eigen::Vector3d> scanned = ScanEverySample(depth, k, point, window, rows, columns);
    INFO("trial " << trial);
    REQUIRE(searched.has_value() == scanned.has_value());
    if (scanned) {
      CHECK(*searched == *scanned);
      ++found;
    }
    ++compared;
  }
  CHECK(found > 100);
  CHECK(found < compared);
}

TEST_CASE("ClosestObservedPoint gives equally near samples to the first in scan order", "[closest_point_search]") {
  const Intrinsics k = SmallIntrinsics();
  // A point on the principal ray; the samples two pixels either side of it at its depth are
  // equally near, and the projection's own sample has no depth.
  const Eigen::Vector3d point(0.0, 0.0, 1.0);
  const int x0 = static_cast<int>(k.cx), y0 = static_cast<int>(k.cy);
  const std::vector<int> rows = {y0 - 2, y0, y0 + 2}, columns = {x0 - 2, x0, x0 + 2};
  const DepthWindowGrid grid{rows.data(), 3, 1, columns.data(), 3, 1};
  for (const bool vertical : {false, true}) {
    cv::Mat depth(k.height, k.width, CV_32F, cv::Scalar(0));
    if (vertical) {
      depth.at<float>(y0 - 2, x0) = depth.at<float>(y0 + 2, x0) = 1.0f;
    } else {
      depth.at<float>(y0, x0 - 2) = depth.at<float>(y0, x0 + 2) = 1.0f;
    }
    const std::optional<Eigen::Vector3d> closest = ClosestObservedPoint(depth, k, point, 0.1, grid);
    INFO((vertical ? "above and below" : "left and right"));
    REQUIRE(closest.has_value());
    CHECK(*closest == k.BackProject(vertical ? Eigen::Vector2d(x0, y0 - 2) : Eigen::Vector2d(x0 - 2, y0), 1.0));
    // Nothing within the window: none.
    CHECK_FALSE(ClosestObservedPoint(depth, k, point, 0.01, grid).has_value());
  }
}

}  // namespace rrbench
