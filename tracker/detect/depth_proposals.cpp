#include "tracker/detect/depth_proposals.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/core/random.h"

namespace rrbench {

void DepthProposalOptions::Check(const std::string& source) const {
  if (cell_px < 1 || cell_px > 16) throw InputError(source, "cell_px", "expected an integer in [1, 16]");
  if (!(join_absolute_m >= 0.0) || !(join_relative >= 0.0) || !(join_absolute_m + join_relative > 0.0)) {
    throw InputError(source, "join_absolute_m", "expected join_absolute_m, join_relative >= 0, not both 0");
  }
  if (plane_iterations < 0) throw InputError(source, "plane_iterations", "expected >= 0 (0: no plane removed)");
  if (!(plane_inlier_m > 0.0) || !(plane_inlier_relative >= 0.0)) {
    throw InputError(source, "plane_inlier_m", "expected plane_inlier_m > 0 and plane_inlier_relative >= 0");
  }
  if (!(plane_min_share > 0.0 && plane_min_share <= 1.0)) {
    throw InputError(source, "plane_min_share", "expected a share in (0, 1]");
  }
  if (!(min_extent > 0.0 && min_extent < max_extent)) {
    throw InputError(source, "min_extent", "expected 0 < min_extent < max_extent");
  }
  if (!(typical_extent > 0.0)) throw InputError(source, "typical_extent", "expected > 0");
  if (min_cells < 1) throw InputError(source, "min_cells", "expected >= 1");
  if (max_proposals < 1) throw InputError(source, "max_proposals", "expected >= 1");
}

nlohmann::json DepthProposalOptions::ToJson() const {
  return {{"cell_px", cell_px},
          {"join_absolute_m", join_absolute_m},
          {"join_relative", join_relative},
          {"plane_iterations", plane_iterations},
          {"plane_inlier_m", plane_inlier_m},
          {"plane_inlier_relative", plane_inlier_relative},
          {"plane_min_share", plane_min_share},
          {"min_extent", min_extent},
          {"max_extent", max_extent},
          {"min_cells", min_cells},
          {"max_proposals", max_proposals},
          {"typical_extent", typical_extent},
          {"seed", seed}};
}

DepthProposalOptions DepthProposalOptions::FromJson(const nlohmann::json& json, const std::string& source) {
  DepthProposalOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("cell_px", options.cell_px);
  reader.Read("join_absolute_m", options.join_absolute_m);
  reader.Read("join_relative", options.join_relative);
  reader.Read("plane_iterations", options.plane_iterations);
  reader.Read("plane_inlier_m", options.plane_inlier_m);
  reader.Read("plane_inlier_relative", options.plane_inlier_relative);
  reader.Read("plane_min_share", options.plane_min_share);
  reader.Read("min_extent", options.min_extent);
  reader.Read("max_extent", options.max_extent);
  reader.Read("min_cells", options.min_cells);
  reader.Read("max_proposals", options.max_proposals);
  reader.Read("typical_extent", options.typical_extent);
  reader.Read("seed", options.seed);
  options.Check(source);
  return options;
}

namespace {

/// The depth on cells: the nearest measured surface in each cell (0 when none).
cv::Mat CellDepth(const cv::Mat& depth, int cell) {
  const int rows = depth.rows / cell, cols = depth.cols / cell;
  cv::Mat cells(rows, cols, CV_32F, cv::Scalar(0.0f));
  for (int r = 0; r < rows; ++r) {
    float* out = cells.ptr<float>(r);
    for (int dy = 0; dy < cell; ++dy) {
      const float* in = depth.ptr<float>(r * cell + dy);
      for (int c = 0; c < cols; ++c) {
        for (int dx = 0; dx < cell; ++dx) {
          const float z = in[c * cell + dx];
          if (z > 0.0f && (out[c] == 0.0f || z < out[c])) out[c] = z;
        }
      }
    }
  }
  return cells;
}

double Tolerance(double absolute, double relative, double z) { return std::max(absolute, relative * z); }

/// Clears the cells of the dominant plane (RANSAC on the cells' 3D points).
void RemoveDominantPlane(cv::Mat& cells, const Intrinsics& k, int cell, const DepthProposalOptions& options) {
  std::vector<Eigen::Vector3d> points;
  std::vector<cv::Point> where;
  for (int r = 0; r < cells.rows; ++r) {
    const float* row = cells.ptr<float>(r);
    for (int c = 0; c < cells.cols; ++c) {
      if (row[c] <= 0.0f) continue;
      const Eigen::Vector2d pixel((c + 0.5) * cell - 0.5, (r + 0.5) * cell - 0.5);
      points.push_back(k.BackProject(pixel, row[c]));
      where.emplace_back(c, r);
    }
  }
  if (points.size() < 3 || options.plane_iterations == 0) return;
  // Inliers are counted on at most 2000 evenly spaced points.
  const size_t step = std::max<size_t>(1, points.size() / 2000);
  Rng rng(options.seed);
  Eigen::Vector3d best_normal = Eigen::Vector3d::Zero();
  double best_offset = 0.0;
  size_t best_count = 0;
  const auto distance_ok = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, double offset) {
    return std::abs(n.dot(p) + offset) <= Tolerance(options.plane_inlier_m, options.plane_inlier_relative, p.z());
  };
  const int64_t last = static_cast<int64_t>(points.size()) - 1;
  for (int i = 0; i < options.plane_iterations; ++i) {
    const Eigen::Vector3d& a = points[rng.UniformInt(0, last)];
    const Eigen::Vector3d& b = points[rng.UniformInt(0, last)];
    const Eigen::Vector3d& c = points[rng.UniformInt(0, last)];
    Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-9) continue;
    normal.normalize();
    const double offset = -normal.dot(a);
    size_t count = 0;
    for (size_t j = 0; j < points.size(); j += step) count += distance_ok(points[j], normal, offset) ? 1 : 0;
    if (count > best_count) {
      best_count = count;
      best_normal = normal;
      best_offset = offset;
    }
  }
  const double share = static_cast<double>(best_count) / static_cast<double>((points.size() + step - 1) / step);
  if (best_count == 0 || share < options.plane_min_share) return;
  for (size_t j = 0; j < points.size(); ++j) {
    if (distance_ok(points[j], best_normal, best_offset)) cells.at<float>(where[j]) = 0.0f;
  }
}

}  // namespace

std::vector<DepthProposal> ProposeFromDepth(const cv::Mat& depth, const Intrinsics& intrinsics, double diameter,
                                            const DepthProposalOptions& options) {
  options.Check();
  if (!(diameter > 0.0)) throw InputError("depth_proposals", "diameter", "expected an object diameter > 0");
  if (depth.empty()) return {};
  if (depth.type() != CV_32F) throw InputError("depth_proposals", "depth", "expected a CV_32F depth image");
  const int cell = options.cell_px;
  cv::Mat cells = CellDepth(depth, cell);
  RemoveDominantPlane(cells, intrinsics, cell, options);

  // Surfaces: cells joined to their 4-neighbours across small depth steps (a flood fill in
  // scan order, so labels are deterministic).
  cv::Mat labels(cells.size(), CV_32S, cv::Scalar(-1));
  struct Surface {
    int cells = 0;
    int min_x, min_y, max_x, max_y;
    std::vector<float> depths;
  };
  std::vector<Surface> surfaces;
  std::vector<cv::Point> stack;
  for (int r = 0; r < cells.rows; ++r) {
    for (int c = 0; c < cells.cols; ++c) {
      if (cells.at<float>(r, c) <= 0.0f || labels.at<int>(r, c) >= 0) continue;
      const int id = static_cast<int>(surfaces.size());
      Surface surface{0, c, r, c, r, {}};
      stack.assign(1, cv::Point(c, r));
      labels.at<int>(r, c) = id;
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        const float z = cells.at<float>(p);
        ++surface.cells;
        surface.depths.push_back(z);
        surface.min_x = std::min(surface.min_x, p.x);
        surface.max_x = std::max(surface.max_x, p.x);
        surface.min_y = std::min(surface.min_y, p.y);
        surface.max_y = std::max(surface.max_y, p.y);
        const cv::Point neighbours[4] = {{p.x + 1, p.y}, {p.x - 1, p.y}, {p.x, p.y + 1}, {p.x, p.y - 1}};
        for (const cv::Point& q : neighbours) {
          if (q.x < 0 || q.y < 0 || q.x >= cells.cols || q.y >= cells.rows || labels.at<int>(q) >= 0) continue;
          const float zq = cells.at<float>(q);
          if (zq <= 0.0f || std::abs(zq - z) > Tolerance(options.join_absolute_m, options.join_relative, z)) continue;
          labels.at<int>(q) = id;
          stack.push_back(q);
        }
      }
      surfaces.push_back(std::move(surface));
    }
  }

  const double focal = 0.5 * (intrinsics.fx + intrinsics.fy);
  const cv::Rect image(0, 0, depth.cols, depth.rows);
  std::vector<DepthProposal> proposals;
  for (size_t id = 0; id < surfaces.size(); ++id) {
    Surface& surface = surfaces[id];
    if (surface.cells < options.min_cells) continue;
    std::nth_element(surface.depths.begin(), surface.depths.begin() + surface.depths.size() / 2, surface.depths.end());
    const double z = surface.depths[surface.depths.size() / 2];
    const int width = (surface.max_x - surface.min_x + 1) * cell, height = (surface.max_y - surface.min_y + 1) * cell;
    const double extent = std::hypot(width, height) * z / focal / diameter;
    if (extent < options.min_extent || extent > options.max_extent) continue;
    DepthProposal proposal;
    proposal.box = cv::Rect(surface.min_x * cell, surface.min_y * cell, width, height) & image;
    proposal.depth = z;
    proposal.extent = extent;
    proposal.mask = cv::Mat::zeros(proposal.box.size(), CV_8U);
    for (int y = 0; y < proposal.box.height; ++y) {
      const int* label = labels.ptr<int>((proposal.box.y + y) / cell);
      const float* measured = depth.ptr<float>(proposal.box.y + y);
      uchar* out = proposal.mask.ptr<uchar>(y);
      for (int x = 0; x < proposal.box.width; ++x) {
        const int column = (proposal.box.x + x) / cell;
        if (column >= labels.cols || (proposal.box.y + y) / cell >= labels.rows) continue;
        if (label[column] != static_cast<int>(id)) continue;
        out[x] = 255;
        if (measured[proposal.box.x + x] > 0.0f) ++proposal.pixels;
      }
    }
    proposals.push_back(std::move(proposal));
  }
  std::stable_sort(proposals.begin(), proposals.end(), [&](const DepthProposal& a, const DepthProposal& b) {
    return std::abs(std::log(a.extent / options.typical_extent)) < std::abs(std::log(b.extent / options.typical_extent));
  });
  if (static_cast<int>(proposals.size()) > options.max_proposals) proposals.resize(options.max_proposals);
  return proposals;
}

}  // namespace rrbench
