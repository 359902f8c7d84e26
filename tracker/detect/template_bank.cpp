#include "tracker/detect/template_bank.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "dataset/render/embree_scene.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/render/renderer.h"
#include "tracker/core/mask_statistics.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench {
namespace {

constexpr int kPoolCells = 8;       // silhouette and relief pools: kPoolCells^2 cells
constexpr int kHistogramCells = 4;  // orientation histograms: kHistogramCells^2 cells
constexpr int kOrientationBins = 8;
constexpr int kNormalBins = kOrientationBins + 1;  // + frontal
constexpr int kMaxSamplesPerAxis = 4;  // source samples per crop pixel and axis, at most
constexpr double kMaxRelief = 0.5;     // relief beyond half the crop's side is an outlier
// A relief block whose norm is below this (every cell at 1/32 of the crop side) is kept small
// instead of being blown up to unit length: a flat face seen frontally has almost no relief,
// and its noise says nothing about the view.
constexpr double kReliefNormFloor = 0.25;
constexpr double kMinFacingCos = 0.4;  // depth blocks use surfaces within 66 degrees of facing
constexpr double kTemplateFill = 0.6;         // of template_size, by the bounding sphere
constexpr double kTemplateDistanceRadii = 8.0;

/// Adds `weight` to the two orientation bins around `angle` (radians), linearly.
void AddOrientation(float* bins, double angle, double weight) {
  double position = angle / (2.0 * M_PI) * kOrientationBins;
  position -= kOrientationBins * std::floor(position / kOrientationBins);
  const int low = static_cast<int>(position) % kOrientationBins;
  const double fraction = position - std::floor(position);
  bins[low] += static_cast<float>(weight * (1.0 - fraction));
  bins[(low + 1) % kOrientationBins] += static_cast<float>(weight * fraction);
}

/// Scales `block` to norm `weight`; a norm below `floor` is divided by `floor` instead.
void NormalizeBlock(float* block, int size, double weight, double floor) {
  double squared = 0.0;
  for (int i = 0; i < size; ++i) squared += double{block[i]} * block[i];
  const double norm = std::max(std::sqrt(squared), floor);
  const float scale = norm > 0.0 ? static_cast<float>(weight / norm) : 0.0f;
  for (int i = 0; i < size; ++i) block[i] *= scale;
}

}  // namespace

void TemplateBankOptions::Check(const std::string& source) const {
  if (crop_size < 8 || crop_size > 256 || crop_size % 8 != 0) {
    throw InputError(source, "crop_size", "expected a multiple of 8 from 8 to 256");
  }
  if (!(crop_padding >= 0.0 && crop_padding <= 1.0)) {
    throw InputError(source, "crop_padding", "expected a number in [0, 1]");
  }
  const double weights[] = {silhouette_weight, contour_weight, relief_weight, normal_weight};
  const char* weight_keys[] = {"silhouette_weight", "contour_weight", "relief_weight", "normal_weight"};
  for (int i = 0; i < 4; ++i) {
    if (!(weights[i] >= 0.0) || !std::isfinite(weights[i])) {
      throw InputError(source, weight_keys[i], "expected a finite number >= 0");
    }
  }
  if (!(silhouette_weight + contour_weight + relief_weight + normal_weight > 0.0)) {
    throw InputError(source, "silhouette_weight/contour_weight/relief_weight/normal_weight",
                     "expected at least one weight > 0");
  }
  if (offline_n_divides < 0 || offline_n_divides > 4) {
    throw InputError(source, "offline_n_divides", "expected 0 to 4");
  }
  if (offline_inplane_steps < 1 || offline_inplane_steps > 360) {
    throw InputError(source, "offline_inplane_steps", "expected 1 to 360");
  }
  if (template_size < 32 || template_size > 1024) {
    throw InputError(source, "template_size", "expected 32 to 1024 pixels");
  }
  if (online_capacity < 1) throw InputError(source, "online_capacity", "expected at least 1");
  if (!(online_min_rotation_gap >= 0.0 && online_min_rotation_gap <= M_PI)) {
    throw InputError(source, "online_min_rotation_gap", "expected radians in [0, pi]");
  }
}

nlohmann::json TemplateBankOptions::ToJson() const {
  return {{"crop_size", crop_size},
          {"crop_padding", crop_padding},
          {"silhouette_weight", silhouette_weight},
          {"contour_weight", contour_weight},
          {"relief_weight", relief_weight},
          {"normal_weight", normal_weight},
          {"offline_n_divides", offline_n_divides},
          {"offline_inplane_steps", offline_inplane_steps},
          {"template_size", template_size},
          {"online_capacity", online_capacity},
          {"online_min_rotation_gap", online_min_rotation_gap}};
}

TemplateBankOptions TemplateBankOptions::FromJson(const nlohmann::json& json,
                                                  const std::string& source) {
  TemplateBankOptions options;
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectKeysNotIn(options.ToJson());
  reader.Read("crop_size", options.crop_size);
  reader.Read("crop_padding", options.crop_padding);
  reader.Read("silhouette_weight", options.silhouette_weight);
  reader.Read("contour_weight", options.contour_weight);
  reader.Read("relief_weight", options.relief_weight);
  reader.Read("normal_weight", options.normal_weight);
  reader.Read("offline_n_divides", options.offline_n_divides);
  reader.Read("offline_inplane_steps", options.offline_inplane_steps);
  reader.Read("template_size", options.template_size);
  reader.Read("online_capacity", options.online_capacity);
  reader.Read("online_min_rotation_gap", options.online_min_rotation_gap);
  options.Check(source);
  return options;
}

int DescriptorSize(const TemplateBankOptions&) {
  const int pools = kPoolCells * kPoolCells, histograms = kHistogramCells * kHistogramCells;
  return pools + histograms * kOrientationBins + pools + histograms * kNormalBins;
}

namespace {

/// The descriptor's crop of a mask and depth image: the bounding square about the mask box's
/// centre (image coordinates), padded, resampled to crop_size x crop_size by area-style
/// sampling of nearest source pixels on a samples x samples grid per crop pixel.
struct DescriptorCrop {
  int size = 0;             ///< crop pixels per side
  Eigen::Vector2d center;   ///< image pixels
  double side = 0.0;        ///< image pixels
  int samples = 1;          ///< source samples per crop pixel and axis
  float inverse_samples = 1.0f;     ///< 1 / samples^2
  std::vector<float> coverage;      ///< per crop pixel: fraction of samples in the mask
  std::vector<float> depth_sum;     ///< per crop pixel: sum of the measured mask samples' depths
  std::vector<int> depth_count;     ///< per crop pixel: how many mask samples have depth
};

DescriptorCrop ResampleCrop(const cv::Mat& mask, const cv::Mat& depth, const cv::Rect& box,
                            const TemplateBankOptions& options) {
  DescriptorCrop crop;
  const int size = options.crop_size;
  crop.size = size;
  crop.center = RectCentre(box);
  const Eigen::Vector2d center = crop.center;
  crop.side = std::max(box.width, box.height) * (1.0 + 2.0 * options.crop_padding);
  const double side = crop.side;
  const double step = side / size;  // image pixels per crop pixel
  const int samples = std::clamp(static_cast<int>(std::ceil(step)), 1, kMaxSamplesPerAxis);
  crop.samples = samples;
  const double sample_step = step / samples;

  const int pixels = size * size;
  crop.coverage.assign(pixels, 0.0f);
  crop.depth_sum.assign(pixels, 0.0f);
  crop.depth_count.assign(pixels, 0);
  std::vector<int> sample_columns(size * samples);
  for (int i = 0; i < size * samples; ++i) {
    const double u = center.x() - 0.5 * side + (i + 0.5) * sample_step;
    sample_columns[i] = static_cast<int>(std::floor(u + 0.5));
  }
  const float inverse_samples = 1.0f / static_cast<float>(samples * samples);
  crop.inverse_samples = inverse_samples;
  const bool has_depth = !depth.empty();
  for (int row = 0; row < size; ++row) {
    for (int sub_row = 0; sub_row < samples; ++sub_row) {
      const double v = center.y() - 0.5 * side + (row * samples + sub_row + 0.5) * sample_step;
      const int y = static_cast<int>(std::floor(v + 0.5));
      if (y < 0 || y >= mask.rows) continue;
      const uchar* mask_row = mask.ptr<uchar>(y);
      const float* depth_row = has_depth ? depth.ptr<float>(y) : nullptr;
      for (int column = 0; column < size; ++column) {
        const int index = row * size + column;
        for (int sub_column = 0; sub_column < samples; ++sub_column) {
          const int x = sample_columns[column * samples + sub_column];
          if (x < 0 || x >= mask.cols || !mask_row[x]) continue;
          crop.coverage[index] += inverse_samples;
          if (depth_row && depth_row[x] > 0.0f) {
            crop.depth_sum[index] += depth_row[x];
            ++crop.depth_count[index];
          }
        }
      }
    }
  }
  return crop;
}

/// The crop's measured pixels as points in the compensated frame, and the scale they fix.
struct CropPoints {
  std::vector<Eigen::Vector3d> points;  ///< per crop pixel, metres; zero where not valid
  std::vector<char> valid;              ///< per crop pixel
  double median_range = 0.0;            ///< median z of the points before outlier rejection
  double crop_metres = 0.0;             ///< the crop's side at the median range
  double pixel_metres = 0.0;            ///< one crop pixel there
};

/// Measured crop pixels as points in the compensated frame, whose z axis is the ray through
/// the crop centre: an off-axis view then reads like the same view on the axis. Only crop
/// pixels wholly inside the mask and mostly measured: depth sensors corrupt the silhouette's
/// outer ring (flying pixels, the background read across the edge).
CropPoints BackProjectCrop(const DescriptorCrop& crop, const Intrinsics& intrinsics) {
  const int size = crop.size;
  const int pixels = size * size;
  const Eigen::Vector2d center = crop.center;
  const double side = crop.side;
  const Eigen::Matrix3d compensation_t = ViewpointCompensation(intrinsics, center).transpose();
  CropPoints result;
  result.points.assign(pixels, Eigen::Vector3d::Zero());
  result.valid.assign(pixels, 0);
  std::vector<double> ranges;
  ranges.reserve(pixels);
  const int all_samples = crop.samples * crop.samples;
  for (int row = 0; row < size; ++row) {
    for (int column = 0; column < size; ++column) {
      const int index = row * size + column;
      if (crop.coverage[index] < 1.0f - 0.5f * crop.inverse_samples || 2 * crop.depth_count[index] < all_samples) {
        continue;
      }
      const Eigen::Vector2d pixel(center.x() + ((column + 0.5) / size - 0.5) * side,
                                  center.y() + ((row + 0.5) / size - 0.5) * side);
      result.points[index] =
          compensation_t * intrinsics.BackProject(pixel, crop.depth_sum[index] / crop.depth_count[index]);
      result.valid[index] = 1;
      ranges.push_back(result.points[index].z());
    }
  }
  if (!ranges.empty()) {
    std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
    result.median_range = ranges[ranges.size() / 2];
  }
  const double focal = 0.5 * (intrinsics.fx + intrinsics.fy);
  result.crop_metres = side * result.median_range / focal;
  result.pixel_metres = result.crop_metres / size;
  return result;
}

/// Outliers leave `valid`: points farther from the median than the object can reach, or off the
/// local surface (the median of the 3 x 3 neighbourhood; a plane at up to 76 degrees passes).
void RejectCropOutliers(int size, CropPoints& crop_points) {
  const std::vector<char>& valid = crop_points.valid;
  const std::vector<Eigen::Vector3d>& points = crop_points.points;
  std::vector<char> inlier(valid);
  for (int row = 0; row < size; ++row) {
    for (int column = 0; column < size; ++column) {
      const int index = row * size + column;
      if (!valid[index]) continue;
      const double range = points[index].z();
      if (std::abs(range - crop_points.median_range) > kMaxRelief * crop_points.crop_metres) {
        inlier[index] = 0;
        continue;
      }
      double neighbourhood[9];
      int count = 0;
      for (int r = std::max(row - 1, 0); r <= std::min(row + 1, size - 1); ++r) {
        for (int c = std::max(column - 1, 0); c <= std::min(column + 1, size - 1); ++c) {
          if (valid[r * size + c]) neighbourhood[count++] = points[r * size + c].z();
        }
      }
      std::nth_element(neighbourhood, neighbourhood + count / 2, neighbourhood + count);
      if (std::abs(range - neighbourhood[count / 2]) > 4.0 * crop_points.pixel_metres) inlier[index] = 0;
    }
  }
  crop_points.valid.swap(inlier);
}

/// The four blocks of the descriptor from the crop and its points, each normalised and
/// weighted, the whole of unit length: pooled silhouette, contour orientation histograms,
/// pooled relief, surface-normal histograms.
Descriptor PoolDescriptor(const DescriptorCrop& crop, const CropPoints& crop_points,
                          const TemplateBankOptions& options) {
  const int size = crop.size;
  const std::vector<float>& coverage = crop.coverage;
  const std::vector<Eigen::Vector3d>& points = crop_points.points;
  const std::vector<char>& valid = crop_points.valid;
  const double median_range = crop_points.median_range;
  const double crop_metres = crop_points.crop_metres;
  const double pixel_metres = crop_points.pixel_metres;
  Descriptor descriptor = Descriptor::Zero(DescriptorSize(options));
  float* silhouette = descriptor.data();
  float* contour = silhouette + kPoolCells * kPoolCells;
  float* relief = contour + kHistogramCells * kHistogramCells * kOrientationBins;
  float* normals = relief + kPoolCells * kPoolCells;
  const int pool = size / kPoolCells, cell = size / kHistogramCells;

  for (int row = 0; row < size; ++row) {
    for (int column = 0; column < size; ++column) {
      const int index = row * size + column;
      const int pool_index = (row / pool) * kPoolCells + column / pool;
      const int cell_index = (row / cell) * kHistogramCells + column / cell;
      silhouette[pool_index] += coverage[index];

      // Contour: the orientation of the coverage gradient (Sobel), weighted by its magnitude.
      if (row > 0 && column > 0 && row < size - 1 && column < size - 1) {
        auto at = [&](int r, int c) { return coverage[r * size + c]; };
        const double gx = (at(row - 1, column + 1) + 2 * at(row, column + 1) + at(row + 1, column + 1)) -
                          (at(row - 1, column - 1) + 2 * at(row, column - 1) + at(row + 1, column - 1));
        const double gy = (at(row + 1, column - 1) + 2 * at(row + 1, column) + at(row + 1, column + 1)) -
                          (at(row - 1, column - 1) + 2 * at(row - 1, column) + at(row - 1, column + 1));
        const double magnitude = std::hypot(gx, gy);
        if (magnitude > 1e-3) {
          AddOrientation(contour + cell_index * kOrientationBins, std::atan2(gy, gx), magnitude);
        }
      }
      if (!valid[index]) continue;

      // Normal from central (else one-sided) differences of neighbours on the same surface.
      auto neighbour = [&](int r, int c) -> const Eigen::Vector3d* {
        if (r < 0 || c < 0 || r >= size || c >= size || !valid[r * size + c]) return nullptr;
        const Eigen::Vector3d& p = points[r * size + c];
        return std::abs(p.z() - points[index].z()) < 4.0 * pixel_metres ? &p : nullptr;
      };
      const Eigen::Vector3d* left = neighbour(row, column - 1);
      const Eigen::Vector3d* right = neighbour(row, column + 1);
      const Eigen::Vector3d* up = neighbour(row - 1, column);
      const Eigen::Vector3d* down = neighbour(row + 1, column);
      if (!(left || right) || !(up || down)) continue;
      const Eigen::Vector3d du = (right ? *right : points[index]) - (left ? *left : points[index]);
      const Eigen::Vector3d dv = (down ? *down : points[index]) - (up ? *up : points[index]);
      Eigen::Vector3d normal = dv.cross(du);  // towards the camera (-z) for x right, y down
      const double norm = normal.norm();
      if (!(norm > 0.0)) continue;
      normal /= norm;
      if (normal.z() > 0.0) normal = -normal;
      // Surfaces seen at grazing angles are left out of both depth blocks: real sensors lose
      // them (docs/rendering.md: tof drops 90% beyond 75 degrees), renders keep them, and
      // their relief spans the object's whole depth in a sliver of the silhouette.
      if (-normal.z() < kMinFacingCos) continue;
      float* bins = normals + cell_index * kNormalBins;
      const double lateral = std::hypot(normal.x(), normal.y());
      if (lateral > 1e-6) AddOrientation(bins, std::atan2(normal.y(), normal.x()), lateral);
      bins[kOrientationBins] += static_cast<float>(-normal.z());

      // Relief: range about the median, in crop sides.
      relief[pool_index] += static_cast<float>((points[index].z() - median_range) / crop_metres);
    }
  }
  for (int i = 0; i < kPoolCells * kPoolCells; ++i) {
    silhouette[i] /= static_cast<float>(pool * pool);
    relief[i] /= static_cast<float>(pool * pool);
  }
  NormalizeBlock(silhouette, kPoolCells * kPoolCells, options.silhouette_weight, 0.0);
  NormalizeBlock(contour, kHistogramCells * kHistogramCells * kOrientationBins, options.contour_weight, 0.0);
  NormalizeBlock(relief, kPoolCells * kPoolCells, options.relief_weight, kReliefNormFloor);
  NormalizeBlock(normals, kHistogramCells * kHistogramCells * kNormalBins, options.normal_weight, 0.0);
  const float norm = descriptor.norm();
  if (norm > 0.0f) descriptor /= norm;
  return descriptor;
}

}  // namespace

Descriptor ComputeDescriptor(const cv::Mat& mask, const cv::Mat& depth,
                             const Intrinsics& intrinsics, const TemplateBankOptions& options) {
  if (mask.type() != CV_8U || mask.cols != intrinsics.width || mask.rows != intrinsics.height) {
    throw std::invalid_argument("ComputeDescriptor: expected a CV_8U mask of the intrinsics' size");
  }
  const bool has_depth = !depth.empty();
  if (has_depth && (depth.type() != CV_32F || depth.size() != mask.size())) {
    throw std::invalid_argument("ComputeDescriptor: expected CV_32F depth of the mask's size");
  }
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return Descriptor();
  const DescriptorCrop crop = ResampleCrop(mask, depth, box, options);
  CropPoints points = BackProjectCrop(crop, intrinsics);
  RejectCropOutliers(crop.size, points);
  return PoolDescriptor(crop, points, options);
}

TemplateBank TemplateBank::BuildOffline(const Mesh& mesh, const Intrinsics& intrinsics,
                                        const TemplateBankOptions& options) {
  options.Check();
  intrinsics.Check("template bank intrinsics", "intrinsics");
  mesh.Check("template bank mesh");
  TemplateBank bank(options);
  bank.offline_ = true;
  const Eigen::AlignedBox3d box = BoundingBox(mesh.vertices);
  bank.center_in_obj_ = box.center();
  double radius = 0.0;
  for (const Eigen::Vector3d& v : mesh.vertices) radius = std::max(radius, (v - bank.center_in_obj_).norm());
  radius = std::max(radius, 1e-6);
  const double distance = kTemplateDistanceRadii * radius;
  const int image_size = options.template_size;
  Intrinsics camera;
  camera.width = camera.height = image_size;
  camera.cx = camera.cy = 0.5 * (image_size - 1);
  camera.fx = 0.5 * kTemplateFill * image_size * std::sqrt(distance * distance - radius * radius) / radius;
  camera.fy = camera.fx * intrinsics.fy / intrinsics.fx;

  EmbreeSceneOptions scene_options;
  scene_options.thread_count = 1;
  EmbreeScene scene(scene_options);
  const int mesh_index = scene.AddMesh(mesh, "template bank mesh");
  RendererOptions renderer_options;
  renderer_options.thread_count = 1;
  const Renderer renderer(scene, renderer_options);

  const std::vector<Eigen::Vector3d> directions = GeodesicSphere(options.offline_n_divides);
  const int steps = options.offline_inplane_steps;
  bank.descriptors_.reserve(directions.size() * steps);
  bank.rotations_.reserve(directions.size() * steps);
  cv::Mat rotated, mask;
  for (const Eigen::Vector3d& direction : directions) {
    const Rigid3d cam_from_obj = LookAtCamera(bank.center_in_obj_, direction, distance);
    const cv::Mat depth = renderer.RenderObjectDepth(mesh_index, cam_from_obj, camera);
    for (int s = 0; s < steps; ++s) {
      const double angle = 2.0 * M_PI * s / steps;
      const Eigen::Matrix3d inplane = AxisAngleRotation(Eigen::Vector3d::UnitZ(), angle);
      // Turning the camera frame about z by `angle` maps image offsets (du, dv) from the
      // principal point by K * Rz * K^-1; depth (z) is unchanged.
      const double c = std::cos(angle), sn = std::sin(angle);
      const double a00 = c, a01 = -sn * camera.fx / camera.fy;
      const double a10 = sn * camera.fy / camera.fx, a11 = c;
      const cv::Matx23d warp(a00, a01, camera.cx - a00 * camera.cx - a01 * camera.cy,
                             a10, a11, camera.cy - a10 * camera.cx - a11 * camera.cy);
      // `rotated` must not share `depth`'s pixels: each copy is warped from the render.
      if (s > 0) cv::warpAffine(depth, rotated, warp, depth.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0.0);
      const cv::Mat& image = s > 0 ? rotated : depth;
      cv::compare(image, 0.0, mask, cv::CMP_GT);
      Descriptor descriptor = ComputeDescriptor(mask, image, camera, options);
      // A view that shows nothing (a flat model seen edge-on) has no descriptor to match: an
      // empty one among the others would break TopK's dot products.
      if (descriptor.size() == 0) continue;
      bank.descriptors_.push_back(std::move(descriptor));
      bank.rotations_.push_back(inplane * cam_from_obj.rotation);
      bank.ages_.push_back(bank.clock_++);
    }
  }
  return bank;
}

void TemplateBank::AddAnchor(const Descriptor& descriptor, const Eigen::Matrix3d& centred_rotation) {
  if (offline_) throw std::logic_error("TemplateBank::AddAnchor: an offline bank takes no anchors");
  if (descriptor.size() == 0 || descriptor.size() != DescriptorSize(options_) || !descriptor.allFinite()) {
    throw std::invalid_argument("TemplateBank::AddAnchor: expected a finite descriptor of " +
                                std::to_string(DescriptorSize(options_)) + " values");
  }
  if (!IsRotation(centred_rotation)) {
    throw std::invalid_argument("TemplateBank::AddAnchor: expected a rotation matrix");
  }
  int nearest = -1;
  double nearest_angle = 0.0;
  for (size_t i = 0; i < rotations_.size(); ++i) {
    const double angle = RotationAngle(rotations_[i], centred_rotation);
    if (nearest < 0 || angle < nearest_angle) {
      nearest = static_cast<int>(i);
      nearest_angle = angle;
    }
  }
  int slot = -1;
  if (nearest >= 0 && nearest_angle < options_.online_min_rotation_gap) {
    slot = nearest;
  } else if (static_cast<int>(rotations_.size()) >= options_.online_capacity) {
    slot = static_cast<int>(std::min_element(ages_.begin(), ages_.end()) - ages_.begin());
  }
  if (slot < 0) {
    descriptors_.push_back(descriptor);
    rotations_.push_back(centred_rotation);
    ages_.push_back(clock_++);
  } else {
    descriptors_[slot] = descriptor;
    rotations_[slot] = centred_rotation;
    ages_[slot] = clock_++;
  }
}

std::vector<TemplateMatch> TemplateBank::TopK(const Descriptor& query, int k) const {
  if (query.size() == 0 || k <= 0 || descriptors_.empty()) return {};
  if (query.size() != descriptors_.front().size()) {
    throw std::invalid_argument("TemplateBank::TopK: expected a query of " +
                                std::to_string(descriptors_.front().size()) + " values, got " +
                                std::to_string(query.size()));
  }
  std::vector<std::pair<float, int>> scored(descriptors_.size());
  for (size_t i = 0; i < descriptors_.size(); ++i) {
    scored[i] = {descriptors_[i].dot(query), static_cast<int>(i)};
  }
  const size_t count = std::min(scored.size(), static_cast<size_t>(k));
  std::partial_sort(scored.begin(), scored.begin() + count, scored.end(),
                    [](const std::pair<float, int>& a, const std::pair<float, int>& b) {
                      return a.first != b.first ? a.first > b.first : a.second < b.second;
                    });
  std::vector<TemplateMatch> matches(count);
  for (size_t i = 0; i < count; ++i) {
    matches[i].index = scored[i].second;
    matches[i].similarity = scored[i].first;
    matches[i].rotation = rotations_[scored[i].second];
  }
  return matches;
}

}  // namespace rrbench
