#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "dataset/core/gt_info.h"
#include "dataset/core/intrinsics.h"
#include "dataset/render/embree_scene.h"

namespace rrbench {

/// A light at infinity. `direction_in_cam` is the direction the light travels (from the light
/// towards the scene), in the camera frame; it need not be unit length but must not be zero.
struct DirectionalLight {
  Eigen::Vector3d direction_in_cam = {0.3, 1.0, 0.6};
  Eigen::Vector3d color = {0.8, 0.8, 0.8};  ///< RGB radiance scale, >= 0
};

/// The lights of a frame, in the camera frame.
struct Lighting {
  std::vector<DirectionalLight> lights = {DirectionalLight{}};
  Eigen::Vector3d ambient = {0.25, 0.25, 0.25};     ///< RGB, added to every lit surface
  Eigen::Vector3d background = {0.0, 0.0, 0.0};     ///< RGB where no surface is hit
};

/// What one Render call computes.
struct RenderOptions {
  bool color = true;         ///< shaded RGB (otherwise `rgb` stays empty)
  bool shadows = true;       ///< hard shadows by one shadow ray per light per hit
  bool object_masks = true;  ///< amodal and visible masks plus GtInfo for every object
  /// bop_toolkit's visibility tolerance (calc_gt_info's delta, 15 mm): an object pixel is visible
  /// when its distance exceeds the scene's by at most this many metres (visib_mode "bop19").
  double visibility_delta_m = 0.015;
  /// Only these image rows are rendered (the others are left 0 / background); default all.
  /// Used for rolling-shutter bands.
  int row_begin = 0;
  int row_end = -1;  ///< exclusive; -1 = height
  /// The reference path: one ray at a time (rtcIntersect1 / rtcOccluded1), no packets, no
  /// threads. Same outputs as the fast path; used by tests to check it.
  bool reference = false;
};

/// The masks and ground-truth info of one object instance (obj_id > 0) in one render.
struct ObjectRender {
  int instance = 0;
  int obj_id = 0;
  cv::Mat mask;        ///< CV_8U, image size, 255 where the object alone covers the pixel (amodal)
  cv::Mat mask_visib;  ///< CV_8U, image size, 255 where it is visible; a subset of `mask`
  /// bop_toolkit calc_gt_info fields: px_count_all and bbox_obj over a canvas three times the
  /// image size centred on it (so the truncated part of the silhouette counts), px_count_valid
  /// from the rendered depth (the generator recounts it on the sensor depth), px_count_visib,
  /// visib_fract = px_count_visib / px_count_all, boxes [x, y, w = max - min, h] unclipped,
  /// bbox_obj only when px_count_visib > 0, as bop_toolkit does.
  GtInfo info;
  /// Pixels of the amodal mask inside the image. With px_count_all it tells out-of-view from
  /// occlusion: px_count_all - px_count_in_image silhouette pixels lie outside the image,
  /// px_count_in_image - px_count_visib are occluded.
  int px_count_in_image = 0;
};

/// The images of one render, all of the intrinsics' size.
struct RenderOutput {
  cv::Mat rgb;           ///< CV_32FC3, linear RGB (not BGR), >= 0; empty unless options.color
  cv::Mat depth;         ///< CV_32F, z in metres along the camera axis, 0 where nothing is hit
  cv::Mat instance_ids;  ///< CV_32S, instance id of the front surface, -1 where nothing is hit
  cv::Mat incidence_cos; ///< CV_32F, |cos| of the angle between view ray and surface normal
  std::vector<ObjectRender> objects;  ///< one per visible instance with obj_id > 0, by instance
  int64_t ray_count = 0;              ///< rays cast (primary, shadow, object-alone)
};

/// Options of a Renderer.
struct RendererOptions {
  /// Worker threads of the fast path; 0 = all hardware threads. The reference path uses one.
  int thread_count = 0;
};

/// The RGB-D ray tracer over an EmbreeScene (camera frame: instance poses are cam_from_obj).
///
/// Camera model (dataset/intrinsics.h): the ray of pixel (c, r) leaves the camera centre through
/// image point (c, r), direction ((c - cx) / fx, (r - cy) / fy, 1), so the ray parameter of a
/// hit is its depth z. Intrinsics may describe a crop or a scaled camera (shift cx, cy; change
/// the size), which is how the tracker renders a region of interest at reduced resolution.
/// The renderer keeps a reference to the scene, which must outlive it; a render reads the
/// committed scene and never rebuilds anything. Render calls are const and may run from
/// several threads at once on the same committed scene.
/// The first Renderer of a process sets glibc's malloc to keep freed memory (M_MMAP_THRESHOLD
/// 256 MiB, M_TRIM_THRESHOLD 512 MiB): page faults on each frame's fresh images cost as much as
/// tracing it (docs/performance.md).
class Renderer {
 public:
  explicit Renderer(const EmbreeScene& scene, const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the committed scene. Throws InputError when the intrinsics fail Intrinsics::Check
  /// (e.g. zero focal length) or a light direction is zero or not finite.
  RenderOutput Render(const Intrinsics& intrinsics, const Lighting& lighting,
                      const RenderOptions& options = {}) const;

  /// Depth (CV_32F, metres, 0 = miss) of mesh `mesh_index` alone at `cam_from_obj`, ignoring
  /// every instance and needing no Commit: the cheap path for a tracker that renders one object
  /// at a hypothesised pose (mask = depth > 0). `reference` as in RenderOptions.
  cv::Mat RenderObjectDepth(int mesh_index, const Rigid3d& cam_from_obj,
                            const Intrinsics& intrinsics, bool reference = false) const;

  /// Casts the primary ray of every pixel into the committed scene and discards the hits: no
  /// shading, no outputs. The ray-casting limit of this machine for benchmarks. Returns the
  /// number of rays cast (width * height).
  int64_t CastPrimaryRays(const Intrinsics& intrinsics) const;

  int thread_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Recounts px_count_valid of each object as bop_toolkit does on a measured depth image:
/// amodal-mask pixels with depth > 0. `depth` is CV_32F of the masks' size.
void RecountValidPixels(std::vector<ObjectRender>& objects, const cv::Mat& depth);

}  // namespace rrbench
