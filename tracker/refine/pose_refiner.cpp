#include "tracker/refine/pose_refiner.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <limits>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "tracker/core/module_timing.h"
#include "tracker/refine/closest_point_search.h"
#include "tracker/refine/refiner_residuals.h"

namespace rrbench {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// A correspondence line of the region term: where the projected contour point should move.
struct LineCorrespondence {
  Eigen::Vector3d point_in_obj;
  Eigen::Vector2d center_px;  // projection at the linearisation pose
  Eigen::Vector2d normal_px;  // unit, outward
  double target_px = 0.0;     // expected contour offset along normal_px
  double variance_px = 1.0;
};

/// A depth correspondence: a model point and normal and the observed point (camera frame).
struct DepthCorrespondence {
  Eigen::Vector3d point_in_obj;
  Eigen::Vector3d normal_in_obj;
  Eigen::Vector3d observed_in_cam;
  double sensor_sigma = 0.0;  ///< the sensor's depth noise at the point's range, metres
};

/// The sensor's depth standard deviation at range z (options.depth_noise_quadratic * z^2).
double SensorDepthSigma(const PoseRefinerOptions& options, double z) { return options.depth_noise_quadratic * z * z; }

/// How much nearer than the model an observation must be to count as an occluder at range z.
double OcclusionMargin(const PoseRefinerOptions& options, double z) {
  return std::max(options.occlusion_threshold, 3.0 * SensorDepthSigma(options, z));
}

/// Samples each side of a projection in the depth term's closest-point window (15 x 15 at most).
constexpr int kMaxDepthSteps = (kMaxDepthWindowSide - 1) / 2;

int RoundToPixel(double coordinate) { return static_cast<int>(std::floor(coordinate + 0.5)); }

float ObservedDepth(const cv::Mat& depth, int x, int y) {
  if (depth.empty() || x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) return 0.0f;
  return depth.at<float>(y, x);
}

/// Smoothed step of ICG: probability that a segment at signed distance x (segments, outward
/// positive) from the contour is foreground, for the function_length segments of a line.
std::vector<double> SmoothedStepForeground(const PoseRefinerOptions& options) {
  const int function_length = options.function_length;
  std::vector<double> step_foreground(function_length);
  for (int m = 0; m < function_length; ++m) {
    const double x = m - 0.5 * (function_length - 1);
    step_foreground[m] = 0.5 - options.step_amplitude * std::tanh(x / (2.0 * options.step_slope));
  }
  return step_foreground;
}

/// A segment's foreground probability from its pixels' summed log posteriors.
double SegmentForeground(double log_foreground, double log_background) {
  return 1.0 / (1.0 + std::exp(std::clamp(log_background - log_foreground, -50.0, 50.0)));
}

/// Region correspondences of the view's contour points at `pose` on pyramid `level`, appended to
/// `lines`; returns the sum of |target offset| (pixels) over them.
double FindRegionCorrespondences(const Frame& frame, const Rigid3d& pose, const ModelView& view, int scale,
                                 double sigma, const std::vector<double>& step_foreground,
                                 const PoseRefinerOptions& options, const ColorHistograms& histograms,
                                 std::vector<LineCorrespondence>* lines) {
  const Intrinsics& k = frame.intrinsics;
  const int function_length = options.function_length;
  const int distribution_length = options.distribution_length;
  const int segments = function_length + distribution_length - 1;
  std::vector<double> segment_foreground(segments);
  std::vector<double> likelihood(distribution_length);
  // With one pixel per segment, a segment's foreground probability depends on its colour bin
  // alone: each bin's is computed once per call (NaN: not yet), by the same expression.
  std::vector<double> bin_foreground;
  if (scale == 1) bin_foreground.assign(histograms.bin_count(), std::numeric_limits<double>::quiet_NaN());
  double offset_sum = 0.0;
  const Eigen::Vector3d camera_in_obj = pose.Inverse().translation;
  for (size_t i = 0; i < view.contour_points.size(); ++i) {
    if (!view.IsSilhouetteFrom(i, camera_in_obj)) continue;
    const Eigen::Vector3d point_in_cam = pose * view.contour_points[i];
    if (point_in_cam.z() <= 0.0) continue;
    const Eigen::Vector2d center = k.Project(point_in_cam);
    Eigen::Vector2d normal =
        ProjectionJacobian(k, point_in_cam) * (pose.rotation * view.contour_normals[i]);
    if (normal.norm() < 1e-9) continue;
    normal.normalize();
    const float observed =
        ObservedDepth(frame.depth, RoundToPixel(center.x()), RoundToPixel(center.y()));
    if (observed > 0.0f && observed < point_in_cam.z() - OcclusionMargin(options, point_in_cam.z())) continue;
    bool inside = true;
    for (int s = 0; s < segments && inside; ++s) {
      double log_f = 0.0, log_b = 0.0;
      int bin = 0;
      const double segment_offset = (s - 0.5 * (segments - 1)) * scale;
      for (int m = 0; m < scale; ++m) {
        const Eigen::Vector2d p = center + (segment_offset + m - 0.5 * (scale - 1)) * normal;
        const int x = RoundToPixel(p.x()), y = RoundToPixel(p.y());
        if (x < 0 || y < 0 || x >= frame.rgb.cols || y >= frame.rgb.rows) {
          inside = false;
          break;
        }
        const cv::Vec3b& color = frame.rgb.at<cv::Vec3b>(y, x);
        bin = histograms.Bin(color);
        log_f += histograms.LogForeground(color);
        log_b += histograms.LogBackground(color);
      }
      if (!inside) break;
      if (scale == 1) {
        double& memo = bin_foreground[bin];
        if (std::isnan(memo)) memo = SegmentForeground(log_f, log_b);
        segment_foreground[s] = memo;
      } else {
        segment_foreground[s] = SegmentForeground(log_f, log_b);
      }
    }
    if (!inside) continue;
    // Each factor lies in [0.5 - a, 0.5 + a] (a < 0.5), so the products of function_length
    // factors stay far from underflow and need no logarithms.
    for (int j = 0; j < distribution_length; ++j) {
      double product = 1.0;
      for (int m = 0; m < function_length; ++m) {
        const double hf = step_foreground[m], pf = segment_foreground[j + m];
        product *= hf * pf + (1.0 - hf) * (1.0 - pf);
      }
      likelihood[j] = product;
    }
    double total = 0.0, mean = 0.0, second = 0.0;
    for (int j = 0; j < distribution_length; ++j) {
      const double p = likelihood[j];
      const double c = j - 0.5 * (distribution_length - 1);
      total += p;
      mean += p * c;
      second += p * c * c;
    }
    mean /= total;
    const double variance = std::max(second / total - mean * mean, 1.0 / 12.0);
    LineCorrespondence line;
    line.point_in_obj = view.contour_points[i];
    line.center_px = center;
    line.normal_px = normal;
    line.target_px = mean * scale;
    line.variance_px = variance * scale * scale + sigma * sigma;
    offset_sum += std::abs(line.target_px);
    lines->push_back(line);
  }
  return offset_sum;
}

/// Depth correspondences of the view's surface points at `pose` on pyramid `level`, appended to
/// `points`: per projection, the window's observed point closest in 3D, or with `projective`
/// the one nearest in the image among those within the Tukey cut-off in depth. Returns how many
/// surface points face the camera inside the image (the inlier fraction's denominator).
int FindDepthCorrespondences(const Frame& frame, const Rigid3d& pose, const ModelView& view, int level,
                             bool projective, const PoseRefinerOptions& options,
                             std::vector<DepthCorrespondence>* points) {
  const Intrinsics& k = frame.intrinsics;
  const cv::Mat& depth = frame.depth;
  const double level_sigma = options.depth_sigmas[level];
  int points_in_view = 0;
  for (size_t i = 0; i < view.surface_points.size(); ++i) {
    const Eigen::Vector3d point_in_cam = pose * view.surface_points[i];
    if (point_in_cam.z() <= 0.0) continue;
    const Eigen::Vector3d normal_in_cam = pose.rotation * view.surface_normals[i];
    if (normal_in_cam.dot(point_in_cam) >= 0.0) continue;
    const Eigen::Vector2d pixel = k.Project(point_in_cam);
    const int cx = RoundToPixel(pixel.x()), cy = RoundToPixel(pixel.y());
    if (cx < 0 || cy < 0 || cx >= k.width || cy >= k.height) continue;
    ++points_in_view;
    const float center_depth = ObservedDepth(depth, cx, cy);
    if (center_depth > 0.0f && center_depth < point_in_cam.z() - OcclusionMargin(options, point_in_cam.z())) {
      continue;
    }
    const double sensor_sigma = SensorDepthSigma(options, point_in_cam.z());
    const double window = std::max(options.depth_windows[level], 2.0 * sensor_sigma);
    const double radius_px = window * k.fx / point_in_cam.z();
    const int steps = std::clamp(static_cast<int>(window / options.depth_stride), 0, kMaxDepthSteps);
    const double stride_px = steps > 0 ? std::max(1.0, radius_px / steps) : 1.0;
    // The window's columns and rows inside the image, in scan order (ties go to the first).
    std::array<int, 2 * kMaxDepthSteps + 1> columns, rows;
    int column_count = 0, row_count = 0, centre_column = 0, centre_row = 0;
    for (int d = -steps; d <= steps; ++d) {
      const int x = RoundToPixel(cx + d * stride_px), y = RoundToPixel(cy + d * stride_px);
      if (d == 0) centre_column = column_count;
      if (x >= 0 && x < depth.cols) columns[column_count++] = x;
      if (d == 0) centre_row = row_count;
      if (y >= 0 && y < depth.rows) rows[row_count++] = y;
    }
    if (projective) {
      const double band = options.tukey_factor * std::hypot(level_sigma, sensor_sigma);
      double best_image_distance = std::numeric_limits<double>::infinity();
      double best_z = 0.0;
      int best_x = -1, best_y = -1;
      for (int r = 0; r < row_count; ++r) {
        const int y = rows[r];
        const float* depth_row = depth.ptr<float>(y);
        const double dy = y - pixel.y();
        for (int c = 0; c < column_count; ++c) {
          const int x = columns[c];
          const double z = depth_row[x];
          if (z <= 0.0 || std::abs(z - point_in_cam.z()) >= band) continue;
          const double dx = x - pixel.x();
          const double image_distance = dx * dx + dy * dy;
          if (image_distance < best_image_distance) {
            best_image_distance = image_distance;
            best_x = x;
            best_y = y;
            best_z = z;
          }
        }
      }
      if (best_x < 0) continue;
      points->push_back({view.surface_points[i], view.surface_normals[i],
                         k.BackProject(Eigen::Vector2d(best_x, best_y), best_z), sensor_sigma});
      continue;
    }
    const DepthWindowGrid grid{rows.data(), row_count, centre_row, columns.data(), column_count, centre_column};
    const std::optional<Eigen::Vector3d> closest = ClosestObservedPoint(depth, k, point_in_cam, window, grid);
    if (!closest) continue;
    points->push_back({view.surface_points[i], view.surface_normals[i], *closest, sensor_sigma});
  }
  return points_in_view;
}

/// What the Gauss-Newton updates of one iteration report.
struct SolveOutcome {
  bool rejected = false;  ///< a step was not finite or too large; `pose` holds the last good one
  double residual_change_region = 0.0;  ///< summed weighted-RMS change of the residuals, px
  double residual_change_depth = 0.0;   ///< likewise, metres
  double weighted_square = 0.0;  ///< of the last update: sum of robust weight * depth residual^2
  double weight_sum = 0.0;       ///< of the last update: sum of robust weights
  int inliers = 0;               ///< of the last update: depth residuals inside the Tukey bound
};

/// Gauss-Newton with Tikhonov regularisation on pyramid `level`, the correspondences held fixed:
/// options.update_iterations steps applied to `pose`.
SolveOutcome SolveGaussNewton(const Intrinsics& k, const std::vector<LineCorrespondence>& lines,
                              const std::vector<DepthCorrespondence>& points, int level,
                              const PoseRefinerOptions& options, double diameter, Rigid3d* pose_inout) {
  Rigid3d& pose = *pose_inout;
  SolveOutcome outcome;
  const double level_sigma = options.depth_sigmas[level];
  for (int update = 0; update < options.update_iterations; ++update) {
    Matrix6d hessian = Matrix6d::Zero();
    Matrix6d region_hessian = Matrix6d::Zero();
    Vector6d gradient = Vector6d::Zero();
    double region_weights = 0.0;
    outcome.weighted_square = outcome.weight_sum = 0.0;
    outcome.inliers = 0;
    for (const LineCorrespondence& line : lines) {
      if ((pose * line.point_in_obj).z() <= 0.0) continue;
      Vector6d jacobian;
      const double residual = RegionResidual(k, pose, line.point_in_obj, line.center_px,
                                             line.normal_px, line.target_px, &jacobian);
      const double weight = 1.0 / line.variance_px;
      region_hessian.noalias() += weight * jacobian * jacobian.transpose();
      gradient.noalias() += weight * residual * jacobian;
      region_weights += weight;
    }
    hessian = region_hessian;
    const Rigid3d obj_from_cam = pose.Inverse();
    double depth_weights = 0.0;
    for (const DepthCorrespondence& point : points) {
      Vector6d jacobian;
      const double residual = DepthResidual(obj_from_cam, point.point_in_obj, point.normal_in_obj,
                                            point.observed_in_cam, &jacobian);
      const double depth_sigma = point.sensor_sigma > 0.0 ? std::hypot(level_sigma, point.sensor_sigma) : level_sigma;
      const double tukey = options.tukey_factor * depth_sigma;
      if (std::abs(residual) >= tukey) continue;
      const double u = residual / tukey;
      const double robust = (1.0 - u * u) * (1.0 - u * u);
      const double weight = robust / (depth_sigma * depth_sigma);
      hessian.noalias() += weight * jacobian * jacobian.transpose();
      gradient.noalias() += weight * residual * jacobian;
      depth_weights += weight;
      outcome.weighted_square += robust * residual * residual;
      outcome.weight_sum += robust;
      ++outcome.inliers;
    }
    const Matrix6d depth_hessian = hessian - region_hessian;
    for (int i = 0; i < 3; ++i) {
      hessian(i, i) += options.tikhonov_rotation;
      hessian(i + 3, i + 3) += options.tikhonov_translation;
    }
    const Vector6d step = -hessian.ldlt().solve(gradient);
    if (!step.allFinite() || step.head<3>().norm() > options.max_step_rotation ||
        step.tail<3>().norm() > options.max_step_diameters * diameter) {
      outcome.rejected = true;
      break;
    }
    pose = ApplyStep(pose, step);
    // How much the step changes the residuals (weighted RMS): small when the objective has
    // settled, even while the pose drifts along a direction nothing observes (the rotation
    // of a symmetric object about its axis).
    const double region_change =
        region_weights > 0.0 ? std::sqrt(step.dot(region_hessian * step) / region_weights) : 0.0;
    const double depth_change =
        depth_weights > 0.0 ? std::sqrt(step.dot(depth_hessian * step) / depth_weights) : 0.0;
    if (update == 0) outcome.residual_change_region = outcome.residual_change_depth = 0.0;
    outcome.residual_change_region += region_change;
    outcome.residual_change_depth += depth_change;
  }
  return outcome;
}

}  // namespace

void PoseRefinerOptions::Check(const std::string& source) const {
  const size_t levels = region_scales.size();
  if (levels == 0) throw InputError(source, "region_scales", "expected at least one level");
  if (region_sigmas.size() != levels || depth_windows.size() != levels ||
      depth_sigmas.size() != levels) {
    throw InputError(source, "region_sigmas/depth_windows/depth_sigmas",
                     "expected as many levels as region_scales (" + std::to_string(levels) + ")");
  }
  for (size_t i = 0; i < levels; ++i) {
    if (region_scales[i] < 1) throw InputError(source, "region_scales", "expected integers >= 1");
    if (!(region_sigmas[i] >= 0.0)) throw InputError(source, "region_sigmas", "expected >= 0");
    if (!(depth_windows[i] > 0.0)) throw InputError(source, "depth_windows", "expected > 0 metres");
    if (!(depth_sigmas[i] > 0.0)) throw InputError(source, "depth_sigmas", "expected > 0 metres");
  }
  if (!use_region && !use_depth) {
    throw InputError(source, "use_region/use_depth", "expected at least one modality");
  }
  if (function_length < 2 || distribution_length < 2) {
    throw InputError(source, "function_length/distribution_length", "expected at least 2");
  }
  if (!(step_amplitude > 0.0 && step_amplitude < 0.5)) {
    throw InputError(source, "step_amplitude", "expected a number in (0, 0.5)");
  }
  if (!(step_slope > 0.0)) throw InputError(source, "step_slope", "expected > 0");
  if (!(region_scale_reference_px >= 0.0 && std::isfinite(region_scale_reference_px))) {
    throw InputError(source, "region_scale_reference_px", "expected a number >= 0 (0: fixed scales)");
  }
  if (!(histogram_rate >= 0.0 && histogram_rate <= 1.0)) {
    throw InputError(source, "histogram_rate", "expected a number in [0, 1]");
  }
  if (!(depth_stride > 0.0)) throw InputError(source, "depth_stride", "expected > 0 metres");
  if (!(tukey_factor > 0.0)) throw InputError(source, "tukey_factor", "expected > 0");
  if (!(occlusion_threshold > 0.0)) throw InputError(source, "occlusion_threshold", "expected > 0");
  if (!(depth_noise_quadratic >= 0.0)) throw InputError(source, "depth_noise_quadratic", "expected >= 0 per metre");
  if (projective_depth_levels < 0 || projective_depth_levels > static_cast<int>(levels)) {
    throw InputError(source, "projective_depth_levels",
                     "expected an integer in [0, " + std::to_string(levels) + "] (the number of levels)");
  }
  if (update_iterations < 1) throw InputError(source, "update_iterations", "expected >= 1");
  if (max_final_iterations < 0) throw InputError(source, "max_final_iterations", "expected >= 0");
  if (!(tikhonov_rotation >= 0.0) || !(tikhonov_translation >= 0.0)) {
    throw InputError(source, "tikhonov_rotation/tikhonov_translation", "expected >= 0");
  }
  if (!(converged_translation > 0.0) || !(converged_rotation > 0.0) || !(converged_region_px > 0.0)) {
    throw InputError(source, "converged_translation/converged_rotation", "expected > 0");
  }
  if (!(max_step_rotation > 0.0) || !(max_step_diameters > 0.0)) {
    throw InputError(source, "max_step_rotation/max_step_diameters", "expected > 0");
  }
}

nlohmann::json PoseRefinerOptions::ToJson() const {
  return {{"use_region", use_region},
          {"region_scales", region_scales},
          {"region_sigmas", region_sigmas},
          {"function_length", function_length},
          {"distribution_length", distribution_length},
          {"step_amplitude", step_amplitude},
          {"step_slope", step_slope},
          {"histogram_rate", histogram_rate},
          {"region_scale_reference_px", region_scale_reference_px},
          {"use_depth", use_depth},
          {"depth_windows", depth_windows},
          {"depth_stride", depth_stride},
          {"depth_sigmas", depth_sigmas},
          {"tukey_factor", tukey_factor},
          {"occlusion_threshold", occlusion_threshold},
          {"depth_noise_quadratic", depth_noise_quadratic},
          {"projective_depth_levels", projective_depth_levels},
          {"update_iterations", update_iterations},
          {"max_final_iterations", max_final_iterations},
          {"tikhonov_rotation", tikhonov_rotation},
          {"tikhonov_translation", tikhonov_translation},
          {"converged_translation", converged_translation},
          {"converged_rotation", converged_rotation},
          {"converged_region_px", converged_region_px},
          {"max_step_rotation", max_step_rotation},
          {"max_step_diameters", max_step_diameters}};
}

PoseRefinerOptions PoseRefinerOptions::FromJson(const nlohmann::json& json,
                                                const std::string& source) {
  PoseRefinerOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("use_region", options.use_region);
  reader.Read("region_scales", options.region_scales);
  reader.Read("region_sigmas", options.region_sigmas);
  reader.Read("function_length", options.function_length);
  reader.Read("distribution_length", options.distribution_length);
  reader.Read("step_amplitude", options.step_amplitude);
  reader.Read("step_slope", options.step_slope);
  reader.Read("histogram_rate", options.histogram_rate);
  reader.Read("region_scale_reference_px", options.region_scale_reference_px);
  reader.Read("use_depth", options.use_depth);
  reader.Read("depth_windows", options.depth_windows);
  reader.Read("depth_stride", options.depth_stride);
  reader.Read("depth_sigmas", options.depth_sigmas);
  reader.Read("tukey_factor", options.tukey_factor);
  reader.Read("occlusion_threshold", options.occlusion_threshold);
  reader.Read("depth_noise_quadratic", options.depth_noise_quadratic);
  reader.Read("projective_depth_levels", options.projective_depth_levels);
  reader.Read("update_iterations", options.update_iterations);
  reader.Read("max_final_iterations", options.max_final_iterations);
  reader.Read("tikhonov_rotation", options.tikhonov_rotation);
  reader.Read("tikhonov_translation", options.tikhonov_translation);
  reader.Read("converged_translation", options.converged_translation);
  reader.Read("converged_rotation", options.converged_rotation);
  reader.Read("converged_region_px", options.converged_region_px);
  reader.Read("max_step_rotation", options.max_step_rotation);
  reader.Read("max_step_diameters", options.max_step_diameters);
  options.Check(source);
  return options;
}

Eigen::Vector3d ViewDirectionInObj(const Rigid3d& cam_from_obj, const Eigen::Vector3d& center_in_obj) {
  const Eigen::Vector3d camera_in_obj = -(cam_from_obj.rotation.transpose() * cam_from_obj.translation);
  const Eigen::Vector3d direction = camera_in_obj - center_in_obj;
  const double norm = direction.norm();
  return norm > 0.0 ? Eigen::Vector3d(direction / norm) : Eigen::Vector3d::UnitZ();
}

PoseRefiner::PoseRefiner(std::shared_ptr<const ViewpointModel> model, double diameter,
                         const PoseRefinerOptions& options)
    : model_(std::move(model)), diameter_(diameter), options_(options) {
  options_.Check();
  if (!model_) throw std::invalid_argument("PoseRefiner: no viewpoint model");
  if (!(diameter_ > 0.0)) diameter_ = 2.0 * model_->bounding_radius();
}

void PoseRefiner::InitializeAppearance(const Frame& frame, const cv::Mat& visible_mask) {
  const cv::Rect box = cv::boundingRect(visible_mask);
  const int ring = std::max(8, std::max(box.width, box.height) / 2);
  histograms_.InitializeFromMask(frame.rgb, visible_mask, ring);
}

void PoseRefiner::UpdateAppearance(const Frame& frame, const Rigid3d& cam_from_obj) {
  const Intrinsics& k = frame.intrinsics;
  const ModelView& view = model_->ClosestView(ViewDirectionInObj(cam_from_obj, model_->center_in_obj()));
  const Eigen::Vector3d center_in_cam = cam_from_obj * model_->center_in_obj();
  if (center_in_cam.z() <= 0.0) return;
  const double radius_px = k.fx * model_->bounding_radius() / center_in_cam.z();
  const int length = std::clamp(static_cast<int>(0.3 * radius_px), 1, 12);
  const int gap = 2;
  const Eigen::Vector3d camera_in_obj = cam_from_obj.Inverse().translation;
  std::vector<cv::Point> foreground, background;
  for (size_t i = 0; i < view.contour_points.size(); ++i) {
    if (!view.IsSilhouetteFrom(i, camera_in_obj)) continue;
    const Eigen::Vector3d point_in_cam = cam_from_obj * view.contour_points[i];
    if (point_in_cam.z() <= 0.0) continue;
    const Eigen::Vector2d center = k.Project(point_in_cam);
    Eigen::Vector2d normal =
        ProjectionJacobian(k, point_in_cam) * (cam_from_obj.rotation * view.contour_normals[i]);
    if (normal.norm() < 1e-9) continue;
    normal.normalize();
    const float observed = ObservedDepth(frame.depth, RoundToPixel(center.x()), RoundToPixel(center.y()));
    if (observed > 0.0f && observed < point_in_cam.z() - OcclusionMargin(options_, point_in_cam.z())) continue;
    for (int step = gap; step < gap + length; ++step) {
      for (int side : {-1, 1}) {
        const Eigen::Vector2d p = center + side * step * normal;
        const int x = RoundToPixel(p.x()), y = RoundToPixel(p.y());
        if (x < 0 || y < 0 || x >= frame.rgb.cols || y >= frame.rgb.rows) continue;
        (side < 0 ? foreground : background).emplace_back(x, y);
      }
    }
  }
  histograms_.Update(frame.rgb, foreground, background, options_.histogram_rate);
}

RefineResult PoseRefiner::Refine(const Frame& frame, const Rigid3d& initial_cam_from_obj,
                                 const RefineSchedule& schedule) const {
  RefineResult result;
  result.cam_from_obj = initial_cam_from_obj;
  result.stage_ms = {{"view_lookup", 0.0}, {"correspondence_region", 0.0},
                     {"correspondence_depth", 0.0}, {"solve", 0.0}};
  const bool use_region = options_.use_region && histograms_.initialized() && !frame.rgb.empty();
  const bool use_depth = options_.use_depth && !frame.depth.empty();
  const int levels = static_cast<int>(options_.region_scales.size());
  const std::vector<double> step_foreground = SmoothedStepForeground(options_);
  // Line segments in proportion to the object's image size below region_scale_reference_px.
  double footprint_factor = 1.0;
  const Eigen::Vector3d center_in_cam = initial_cam_from_obj * model_->center_in_obj();
  if (options_.region_scale_reference_px > 0.0 && center_in_cam.z() > 0.0) {
    const double footprint_px = 2.0 * frame.intrinsics.fx * model_->bounding_radius() / center_in_cam.z();
    footprint_factor = std::min(1.0, footprint_px / options_.region_scale_reference_px);
  }
  result.region_scale_factor = footprint_factor;
  std::vector<int> scales(levels);
  for (int l = 0; l < levels; ++l) {
    scales[l] = std::max(1, static_cast<int>(std::lround(options_.region_scales[l] * footprint_factor)));
  }

  Rigid3d pose = initial_cam_from_obj;
  std::vector<LineCorrespondence> lines;
  std::vector<DepthCorrespondence> points;
  const int final_iterations = schedule.max_final_iterations < 0
                                   ? options_.max_final_iterations
                                   : std::min(schedule.max_final_iterations, options_.max_final_iterations);
  const int first_level = schedule.finest_only ? levels - 1 : 0;
  const int total_iterations = levels - first_level + final_iterations;
  for (int iteration = 0; iteration < total_iterations; ++iteration) {
    const int level = std::min(first_level + iteration, levels - 1);
    const Rigid3d pose_before = pose;

    TimingClock::time_point start = TimingClock::now();
    const int view_index =
        model_->ClosestViewIndex(ViewDirectionInObj(pose, model_->center_in_obj()));
    const ModelView& view = model_->views()[view_index];
    result.view_index = view_index;
    result.stage_ms["view_lookup"] += MillisecondsSince(start);

    start = TimingClock::now();
    lines.clear();
    double offset_sum = 0.0;
    if (use_region) {
      offset_sum = FindRegionCorrespondences(frame, pose, view, scales[level], options_.region_sigmas[level], step_foreground, options_,
                                             histograms_, &lines);
    }
    result.stage_ms["correspondence_region"] += MillisecondsSince(start);

    start = TimingClock::now();
    points.clear();
    int points_in_view = 0;
    if (use_depth) points_in_view = FindDepthCorrespondences(
        frame, pose, view, level, level >= levels - options_.projective_depth_levels, options_, &points);
    result.stage_ms["correspondence_depth"] += MillisecondsSince(start);

    if (lines.empty() && points.empty()) {
      result.failure = "no data";
      break;
    }

    start = TimingClock::now();
    const SolveOutcome solve = SolveGaussNewton(frame.intrinsics, lines, points, level, options_, diameter_, &pose);
    result.stage_ms["solve"] += MillisecondsSince(start);
    result.iterations = iteration + 1;
    result.region_lines = static_cast<int>(lines.size());
    result.depth_points = static_cast<int>(points.size());
    result.region_mean_offset_px = lines.empty() ? 0.0 : offset_sum / lines.size();
    result.depth_rms_m = solve.weight_sum > 0.0 ? std::sqrt(solve.weighted_square / solve.weight_sum) : 0.0;
    result.depth_inlier_fraction = points_in_view > 0 ? double(solve.inliers) / points_in_view : 0.0;
    if (solve.rejected) {
      result.failure = "step too large";
      break;
    }
    pose.rotation = NearestRotation(pose.rotation);
    result.cam_from_obj = pose;
    if (level == levels - 1) {
      const double moved_rotation = RotationAngle(pose_before.rotation, pose.rotation);
      const double moved_translation = (pose.translation - pose_before.translation).norm();
      const bool pose_settled = moved_rotation < options_.converged_rotation &&
                                moved_translation < options_.converged_translation;
      const bool residuals_settled = solve.residual_change_region < options_.converged_region_px &&
                                     solve.residual_change_depth < options_.converged_translation;
      if (pose_settled || residuals_settled) {
        result.converged = true;
        break;
      }
    }
  }
  if (!result.converged && result.failure.empty()) result.failure = "not converged";
  return result;
}

}  // namespace rrbench
