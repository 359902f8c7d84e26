#include "dataset/render/renderer.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

constexpr int kLanes = 16;       // rays per packet (rtcIntersect16)
constexpr int kBlockWidth = 4;   // a packet covers 4 x 4 pixels
constexpr int kBlockHeight = 4;
constexpr int kTileWidth = 16;   // a task covers 16 x 8 pixels
constexpr int kTileHeight = 8;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// Up to sixteen rays of one packet, in the frame of the scene they are cast into.
///
/// Inactive lanes must still hold finite rays: Debian's Embree is built with assertions, and on a
/// CPU without AVX-512 it splits a 16-ray packet into two of 8 and asserts that every ray of each
/// half is valid, inactive lanes included (uninitialised lanes aborted generation with
/// `all(valid, ray.valid())`). Zero-initialised lanes are valid and are never read back.
struct RayBlock {
  alignas(64) float org[3][kLanes] = {};
  alignas(64) float dir[3][kLanes] = {};
  alignas(64) int valid[kLanes];  // -1 active, 0 inactive (Embree's packet convention)
  int column[kLanes];
  int row[kLanes];
};

struct Hit {
  float t = 0.0f;
  int instance = -1;  // -1 miss; for object-alone rays 0 on a hit
  int primitive = -1;
  float u = 0.0f, v = 0.0f;
};

void Intersect(RTCScene scene, const RayBlock& block, Hit hits[kLanes], bool reference) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (reference) {
    for (int lane = 0; lane < kLanes; ++lane) {
      hits[lane] = Hit();
      if (!block.valid[lane]) continue;
      RTCRayHit ray_hit;
      ray_hit.ray.org_x = block.org[0][lane];
      ray_hit.ray.org_y = block.org[1][lane];
      ray_hit.ray.org_z = block.org[2][lane];
      ray_hit.ray.dir_x = block.dir[0][lane];
      ray_hit.ray.dir_y = block.dir[1][lane];
      ray_hit.ray.dir_z = block.dir[2][lane];
      ray_hit.ray.tnear = 0.0f;
      ray_hit.ray.tfar = kInfinity;
      ray_hit.ray.time = 0.0f;
      ray_hit.ray.mask = 0xFFFFFFFFu;
      ray_hit.ray.id = 0;
      ray_hit.ray.flags = 0;
      ray_hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      ray_hit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &ray_hit);
      if (ray_hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      const unsigned instance = ray_hit.hit.instID[0];
      hits[lane].t = ray_hit.ray.tfar;
      hits[lane].instance = instance == RTC_INVALID_GEOMETRY_ID ? 0 : static_cast<int>(instance);
      hits[lane].primitive = static_cast<int>(ray_hit.hit.primID);
      hits[lane].u = ray_hit.hit.u;
      hits[lane].v = ray_hit.hit.v;
    }
    return;
  }
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit16 packet;
  for (int lane = 0; lane < kLanes; ++lane) {
    packet.ray.org_x[lane] = block.org[0][lane];
    packet.ray.org_y[lane] = block.org[1][lane];
    packet.ray.org_z[lane] = block.org[2][lane];
    packet.ray.dir_x[lane] = block.dir[0][lane];
    packet.ray.dir_y[lane] = block.dir[1][lane];
    packet.ray.dir_z[lane] = block.dir[2][lane];
    packet.ray.tnear[lane] = 0.0f;
    packet.ray.tfar[lane] = kInfinity;
    packet.ray.time[lane] = 0.0f;
    packet.ray.mask[lane] = 0xFFFFFFFFu;
    packet.ray.id[lane] = static_cast<unsigned>(lane);
    packet.ray.flags[lane] = 0;
    packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(block.valid, scene, &context, &packet);
  for (int lane = 0; lane < kLanes; ++lane) {
    hits[lane] = Hit();
    if (!block.valid[lane] || packet.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) continue;
    const unsigned instance = packet.hit.instID[0][lane];
    hits[lane].t = packet.ray.tfar[lane];
    hits[lane].instance = instance == RTC_INVALID_GEOMETRY_ID ? 0 : static_cast<int>(instance);
    hits[lane].primitive = static_cast<int>(packet.hit.primID[lane]);
    hits[lane].u = packet.hit.u[lane];
    hits[lane].v = packet.hit.v[lane];
  }
}

/// occluded[lane] = true when the ray hits anything in (0, inf).
void Occluded(RTCScene scene, const RayBlock& block, bool occluded[kLanes], bool reference) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (reference) {
    for (int lane = 0; lane < kLanes; ++lane) {
      occluded[lane] = false;
      if (!block.valid[lane]) continue;
      RTCRay ray;
      ray.org_x = block.org[0][lane];
      ray.org_y = block.org[1][lane];
      ray.org_z = block.org[2][lane];
      ray.dir_x = block.dir[0][lane];
      ray.dir_y = block.dir[1][lane];
      ray.dir_z = block.dir[2][lane];
      ray.tnear = 0.0f;
      ray.tfar = kInfinity;
      ray.time = 0.0f;
      ray.mask = 0xFFFFFFFFu;
      ray.id = 0;
      ray.flags = 0;
      rtcOccluded1(scene, &context, &ray);
      occluded[lane] = ray.tfar < 0.0f;
    }
    return;
  }
  RTCRay16 packet;
  for (int lane = 0; lane < kLanes; ++lane) {
    packet.org_x[lane] = block.org[0][lane];
    packet.org_y[lane] = block.org[1][lane];
    packet.org_z[lane] = block.org[2][lane];
    packet.dir_x[lane] = block.dir[0][lane];
    packet.dir_y[lane] = block.dir[1][lane];
    packet.dir_z[lane] = block.dir[2][lane];
    packet.tnear[lane] = 0.0f;
    packet.tfar[lane] = kInfinity;
    packet.time[lane] = 0.0f;
    packet.mask[lane] = 0xFFFFFFFFu;
    packet.id[lane] = static_cast<unsigned>(lane);
    packet.flags[lane] = 0;
  }
  rtcOccluded16(block.valid, scene, &context, &packet);
  for (int lane = 0; lane < kLanes; ++lane) {
    occluded[lane] = block.valid[lane] && packet.tfar[lane] < 0.0f;
  }
}

/// Camera rays of the pixels of one 4 x 2 block clipped to [column_end, row_end), optionally
/// mapped into an object frame by obj_from_cam. Returns the number of active lanes.
int MakeCameraRays(const Intrinsics& intrinsics, int column0, int row0, int column_end,
                   int row_end, const Eigen::Matrix3f* obj_from_cam_rotation,
                   const Eigen::Vector3f* obj_from_cam_translation, RayBlock& block) {
  int active = 0;
  const double inverse_fx = 1.0 / intrinsics.fx, inverse_fy = 1.0 / intrinsics.fy;
  for (int lane = 0; lane < kLanes; ++lane) {
    const int column = column0 + lane % kBlockWidth, row = row0 + lane / kBlockWidth;
    block.column[lane] = column;
    block.row[lane] = row;
    block.valid[lane] = (column < column_end && row < row_end) ? -1 : 0;
    active += block.valid[lane] ? 1 : 0;
    // Multiplying by the inverse focal lengths: two divisions per ray were a tenth of the
    // shading loop.
    Eigen::Vector3f direction(static_cast<float>((column - intrinsics.cx) * inverse_fx),
                              static_cast<float>((row - intrinsics.cy) * inverse_fy), 1.0f);
    Eigen::Vector3f origin = Eigen::Vector3f::Zero();
    if (obj_from_cam_rotation) {
      direction = *obj_from_cam_rotation * direction;
      origin = *obj_from_cam_translation;
    }
    for (int k = 0; k < 3; ++k) {
      block.org[k][lane] = origin[k];
      block.dir[k][lane] = direction[k];
    }
  }
  return active;
}

/// Calls `body(column0, row0, column_end, row_end)` for each tile of the rectangle, on the arena
/// (fast path) or in raster order on this thread (reference path).
template <typename Body>
void ForEachTile(int column_begin, int row_begin, int column_end, int row_end, bool reference,
                 tbb::task_arena& arena, const Body& body) {
  if (column_end <= column_begin || row_end <= row_begin) return;
  if (reference) {
    for (int row = row_begin; row < row_end; row += kTileHeight) {
      for (int column = column_begin; column < column_end; column += kTileWidth) {
        body(column, row, std::min(column + kTileWidth, column_end),
             std::min(row + kTileHeight, row_end));
      }
    }
    return;
  }
  const int tiles_x = (column_end - column_begin + kTileWidth - 1) / kTileWidth;
  const int tiles_y = (row_end - row_begin + kTileHeight - 1) / kTileHeight;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 0, tiles_x),
                      [&](const tbb::blocked_range2d<int>& range) {
                        for (int ty = range.rows().begin(); ty < range.rows().end(); ++ty) {
                          for (int tx = range.cols().begin(); tx < range.cols().end(); ++tx) {
                            const int column = column_begin + tx * kTileWidth;
                            const int row = row_begin + ty * kTileHeight;
                            body(column, row, std::min(column + kTileWidth, column_end),
                                 std::min(row + kTileHeight, row_end));
                          }
                        }
                      });
  });
}

/// Per-instance data the shading needs, gathered once per render.
struct InstanceView {
  const Mesh* mesh = nullptr;
  const std::vector<Eigen::Vector3d>* face_normals = nullptr;
  const std::vector<uint8_t>* smooth_faces = nullptr;
  const Material* material = nullptr;
  Eigen::Matrix3d rotation;     // cam_from_obj
  Eigen::Vector3d translation;
  int obj_id = 0;
  bool visible = true;
  bool procedural = false;      // the albedo needs the object-frame point
};

struct SurfacePoint {
  Eigen::Vector3d point_in_cam;
  Eigen::Vector3d normal;            // shading normal, camera frame, facing the viewer
  Eigen::Vector3d geometric_normal;  // camera frame, facing the viewer
};

/// The surface at a hit of camera ray `ray` (direction with z = 1, so the point is t * ray).
/// The shading normal is only interpolated when `shading` is set.
SurfacePoint Surface(const InstanceView& view, const Hit& hit, const Eigen::Vector3d& ray,
                     bool shading) {
  SurfacePoint surface;
  surface.point_in_cam = static_cast<double>(hit.t) * ray;
  Eigen::Vector3d geometric = view.rotation * (*view.face_normals)[hit.primitive];
  if (geometric.dot(ray) > 0) geometric = -geometric;
  surface.geometric_normal = geometric;
  surface.normal = geometric;
  if (shading && (*view.smooth_faces)[hit.primitive]) {
    const Mesh& mesh = *view.mesh;
    const Eigen::Vector3i& triangle = mesh.triangles[hit.primitive];
    const double u = hit.u, v = hit.v, w = 1.0 - u - v;
    Eigen::Vector3d normal = view.rotation * (w * mesh.normals[triangle[0]] +
                                              u * mesh.normals[triangle[1]] +
                                              v * mesh.normals[triangle[2]]);
    const double norm = normal.norm();
    if (norm > 0) {
      normal /= norm;
      surface.normal = normal.dot(geometric) < 0 ? Eigen::Vector3d(-normal) : normal;
    }
  }
  return surface;
}

Eigen::Vector3d Albedo(const InstanceView& view, const Hit& hit) {
  const Mesh& mesh = *view.mesh;
  const Material& material = *view.material;
  const Eigen::Vector3i& triangle = mesh.triangles[hit.primitive];
  const double u = hit.u, v = hit.v, w = 1.0 - u - v;
  if (material.use_mesh_texture && !mesh.texture.empty()) {
    const Eigen::Vector2d uv =
        w * mesh.uvs[triangle[0]] + u * mesh.uvs[triangle[1]] + v * mesh.uvs[triangle[2]];
    return SampleTexture(mesh.texture, uv);
  }
  Eigen::Vector3d base = material.albedo;
  if (material.use_vertex_colors && !mesh.colors.empty()) {
    base = w * mesh.colors[triangle[0]] + u * mesh.colors[triangle[1]] + v * mesh.colors[triangle[2]];
  }
  if (!view.procedural) return base;
  const Eigen::Vector3d point_in_obj = w * mesh.vertices[triangle[0]] +
                                       u * mesh.vertices[triangle[1]] +
                                       v * mesh.vertices[triangle[2]];
  return material.procedural.Evaluate(point_in_obj, base);
}

/// x^exponent, by repeated squaring when the exponent is a small whole number (Blinn-Phong
/// exponents usually are; std::pow was a tenth of a frame's time).
double Power(double x, double exponent) {
  const int whole = static_cast<int>(exponent);
  if (whole != exponent || whole > 1024) return std::pow(x, exponent);
  double result = 1.0;
  for (int bits = whole; bits > 0; bits >>= 1) {
    if (bits & 1) result *= x;
    x *= x;
  }
  return result;
}

struct Box {
  int min_x = std::numeric_limits<int>::max(), min_y = std::numeric_limits<int>::max();
  int max_x = std::numeric_limits<int>::min(), max_y = std::numeric_limits<int>::min();
  void Extend(int x, int y) {
    min_x = std::min(min_x, x);
    min_y = std::min(min_y, y);
    max_x = std::max(max_x, x);
    max_y = std::max(max_y, y);
  }
  bool empty() const { return max_x < min_x; }
  std::array<int, 4> Bop() const {  // bop_toolkit calc_2d_bbox: [x, y, max - min, max - min]
    if (empty()) return {-1, -1, -1, -1};
    return {min_x, min_y, max_x - min_x, max_y - min_y};
  }
};

/// What the shading pass needs of every instance of the scene, by instance index.
std::vector<InstanceView> MakeInstanceViews(const EmbreeScene& scene) {
  std::vector<InstanceView> views(scene.instance_count());
  for (int instance = 0; instance < scene.instance_count(); ++instance) {
    InstanceView& view = views[instance];
    view.mesh = &scene.mesh(scene.instance_mesh(instance));
    view.face_normals = &scene.face_normals(scene.instance_mesh(instance));
    view.smooth_faces = &scene.smooth_faces(scene.instance_mesh(instance));
    view.material = &scene.instance_material(instance);
    view.procedural = view.material->procedural.kind != ProceduralTexture::Kind::kNone;
    view.rotation = scene.instance_pose(instance).rotation;
    view.translation = scene.instance_pose(instance).translation;
    view.obj_id = scene.instance_obj_id(instance);
    view.visible = scene.instance_visible(instance);
  }
  return views;
}

/// Blinn-Phong terms below 1e-4 (a fortieth of an 8-bit step) are skipped:
/// specular * cos(n, h)^shininess >= 1e-4 needs cos(n, h) above this cutoff, per instance.
std::vector<double> SpecularCutoffs(const std::vector<InstanceView>& views) {
  std::vector<double> specular_cutoff(views.size());
  for (size_t instance = 0; instance < views.size(); ++instance) {
    const Material& material = *views[instance].material;
    specular_cutoff[instance] =
        material.specular > 0.0 ? std::pow(std::min(1.0, 1e-4 / material.specular), 1.0 / material.shininess) : 1.0;
  }
  return specular_cutoff;
}

/// A pixel rectangle [column_begin, column_end) x [row_begin, row_end) on bop_toolkit's canvas
/// of 3x the image (columns from -width to 2 width, rows likewise).
struct CanvasRect {
  int column_begin = 0, row_begin = 0, column_end = 0, row_end = 0;
};

/// Where the object alone is traced: the projection of the mesh's bounding box clipped to the
/// half-space in front of the camera (a convex polytope there projects into the hull of its
/// vertices' projections), on the canvas. A box wholly behind the camera gives an empty rectangle.
CanvasRect ObjectCanvas(const InstanceView& view, const Intrinsics& intrinsics) {
  const int width = intrinsics.width, height = intrinsics.height;
  CanvasRect canvas{-width, -height, 2 * width, 2 * height};
  const Eigen::AlignedBox3d box = BoundingBox(view.mesh->vertices);
  Eigen::Vector3d corners[8];
  for (int corner = 0; corner < 8; ++corner) {
    corners[corner] =
        view.rotation * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)) +
        view.translation;
  }
  constexpr double kNearZ = 1e-9;
  std::vector<Eigen::Vector3d> front;
  for (int a = 0; a < 8; ++a) {
    if (corners[a].z() > kNearZ) front.push_back(corners[a]);
    for (int bit = 1; bit < 8; bit <<= 1) {  // the 12 edges join corners one bit apart
      const int b = a | bit;
      if (b == a) continue;
      const double za = corners[a].z() - kNearZ, zb = corners[b].z() - kNearZ;
      if ((za > 0) != (zb > 0)) {
        front.push_back(corners[a] + za / (za - zb) * (corners[b] - corners[a]));
      }
    }
  }
  if (front.empty()) {
    canvas.column_end = canvas.column_begin;  // nothing in front of the camera: an empty rectangle
    return canvas;
  }
  double min_u = std::numeric_limits<double>::max(), min_v = min_u;
  double max_u = std::numeric_limits<double>::lowest(), max_v = max_u;
  for (const Eigen::Vector3d& point : front) {
    const Eigen::Vector2d pixel = intrinsics.Project(
        Eigen::Vector3d(point.x(), point.y(), std::max(point.z(), kNearZ)));
    min_u = std::min(min_u, pixel.x());
    max_u = std::max(max_u, pixel.x());
    min_v = std::min(min_v, pixel.y());
    max_v = std::max(max_v, pixel.y());
  }
  auto clamp = [](double value, int low, int high) {
    return static_cast<int>(std::min<double>(std::max<double>(value, low), high));
  };
  canvas.column_begin = clamp(std::floor(min_u + 0.5) - 1, -width, 2 * width);
  canvas.column_end = clamp(std::floor(max_u + 0.5) + 2, -width, 2 * width);
  canvas.row_begin = clamp(std::floor(min_v + 0.5) - 1, -height, 2 * height);
  canvas.row_end = clamp(std::floor(max_v + 0.5) + 2, -height, 2 * height);
  return canvas;
}

/// The amodal and visible masks and bop_toolkit's GtInfo of one object from its depth alone
/// (`alone`, over `canvas`) and the scene depth: a pixel is visible where the object's distance
/// exceeds the scene's by at most visibility_delta_m, or the scene has no depth there.
ObjectRender MaskObject(int instance, int obj_id, const cv::Mat& alone, const CanvasRect& canvas,
                        const cv::Mat& scene_depth_image, const Intrinsics& intrinsics,
                        double visibility_delta_m) {
  const int width = intrinsics.width, height = intrinsics.height;
  ObjectRender object;
  object.instance = instance;
  object.obj_id = obj_id;
  object.mask = cv::Mat(height, width, CV_8U, cv::Scalar(0));
  object.mask_visib = cv::Mat(height, width, CV_8U, cv::Scalar(0));
  Box box_all, box_visib;
  int count_all = 0, count_in_image = 0, count_valid = 0, count_visib = 0;
  for (int r = 0; r < alone.rows; ++r) {
    const int row = r + canvas.row_begin;
    const float* depth_alone = alone.ptr<float>(r);
    for (int c = 0; c < alone.cols; ++c) {
      if (!(depth_alone[c] > 0.0f)) continue;
      const int column = c + canvas.column_begin;
      ++count_all;
      box_all.Extend(column, row);
      if (column < 0 || row < 0 || column >= width || row >= height) continue;
      ++count_in_image;
      object.mask.at<uint8_t>(row, column) = 255;
      const float scene_depth = scene_depth_image.at<float>(row, column);
      if (scene_depth > 0.0f) ++count_valid;
      // bop_toolkit's distances: depth times the length of the pixel's ray with z = 1.
      const double x = (column - intrinsics.cx) / intrinsics.fx;
      const double y = (row - intrinsics.cy) / intrinsics.fy;
      const double ray_length = std::sqrt(1.0 + x * x + y * y);
      const double difference =
          (static_cast<double>(depth_alone[c]) - scene_depth) * ray_length;
      if (difference <= visibility_delta_m || scene_depth == 0.0f) {
        ++count_visib;
        box_visib.Extend(column, row);
        object.mask_visib.at<uint8_t>(row, column) = 255;
      }
    }
  }
  object.px_count_in_image = count_in_image;
  object.info.px_count_all = count_all;
  object.info.px_count_valid = count_valid;
  object.info.px_count_visib = count_visib;
  object.info.visib_fract = count_all > 0 ? static_cast<double>(count_visib) / count_all : 0.0;
  if (count_visib > 0) {
    object.info.bbox_obj = box_all.Bop();
    object.info.bbox_visib = box_visib.Bop();
  }
  return object;
}

/// What the shading pass of one Render call reads.
struct ShadingContext {
  const Intrinsics& intrinsics;
  RTCScene top;
  const std::vector<InstanceView>& views;
  const std::vector<Eigen::Vector3d>& to_light;  ///< unit, towards each light
  const Lighting& lighting;
  const RenderOptions& options;
  const std::vector<double>& specular_cutoff;
  cv::Vec3f background;
  bool reference;
};

/// Traces and shades the pixels of one tile [x0, x1) x [y0, y1) into `output` (depth, instance
/// ids, incidence, and RGB with shadows when options.color); returns the rays cast.
int64_t ShadeTile(const ShadingContext& context, int x0, int y0, int x1, int y1, RenderOutput& output) {
  int64_t tile_rays = 0;
  RayBlock block, shadow_block;
  Hit hits[kLanes];
  SurfacePoint surfaces[kLanes];
  Eigen::Vector3d albedo[kLanes];
  Eigen::Vector3d radiance[kLanes];
  Eigen::Vector3d to_eye[kLanes];
  double ray_length[kLanes];
  bool occluded[kLanes];
  for (int row = y0; row < y1; row += kBlockHeight) {
    for (int column = x0; column < x1; column += kBlockWidth) {
      tile_rays += MakeCameraRays(context.intrinsics, column, row, x1, y1, nullptr, nullptr, block);
      Intersect(context.top, block, hits, context.reference);
      bool any_hit = false;
      for (int lane = 0; lane < kLanes; ++lane) {
        if (!block.valid[lane]) continue;
        if (hits[lane].instance < 0) {
          const int r = block.row[lane], c = block.column[lane];
          output.depth.at<float>(r, c) = 0.0f;
          output.instance_ids.at<int>(r, c) = -1;
          output.incidence_cos.at<float>(r, c) = 0.0f;
          if (context.options.color) output.rgb.at<cv::Vec3f>(r, c) = context.background;
          continue;
        }
        any_hit = true;
        const Eigen::Vector3d ray(block.dir[0][lane], block.dir[1][lane], block.dir[2][lane]);
        ray_length[lane] = ray.norm();
        const InstanceView& view = context.views[hits[lane].instance];
        surfaces[lane] = Surface(view, hits[lane], ray, context.options.color);
        to_eye[lane] = -ray / ray_length[lane];
        const int r = block.row[lane], c = block.column[lane];
        output.depth.at<float>(r, c) = hits[lane].t;
        output.instance_ids.at<int>(r, c) = hits[lane].instance;
        output.incidence_cos.at<float>(r, c) =
            static_cast<float>(surfaces[lane].geometric_normal.dot(to_eye[lane]));
        if (context.options.color) {
          albedo[lane] = Albedo(view, hits[lane]);
          radiance[lane] = albedo[lane].cwiseProduct(context.lighting.ambient);
        }
      }
      if (!context.options.color || !any_hit) continue;
      for (size_t light = 0; light < context.lighting.lights.size(); ++light) {
        const Eigen::Vector3d& l = context.to_light[light];
        int shadow_active = 0;
        for (int lane = 0; lane < kLanes; ++lane) {
          shadow_block.valid[lane] = 0;
          if (!block.valid[lane] || hits[lane].instance < 0) continue;
          if (surfaces[lane].geometric_normal.dot(l) <= 0.0) continue;  // faces away
          if (!context.options.shadows) {
            shadow_block.valid[lane] = -1;
            continue;
          }
          // Offset along the normal scaled with distance: float hit points carry ~1e-7
          // relative error, and a too-small offset makes the surface shadow itself.
          const double offset = 1e-4 * std::max(1.0, hits[lane].t * ray_length[lane]);
          const Eigen::Vector3d origin =
              surfaces[lane].point_in_cam + offset * surfaces[lane].geometric_normal;
          for (int k = 0; k < 3; ++k) {
            shadow_block.org[k][lane] = static_cast<float>(origin[k]);
            shadow_block.dir[k][lane] = static_cast<float>(l[k]);
          }
          shadow_block.valid[lane] = -1;
          ++shadow_active;
        }
        if (context.options.shadows && shadow_active > 0) {
          tile_rays += shadow_active;
          Occluded(context.top, shadow_block, occluded, context.reference);
        } else {
          for (bool& o : occluded) o = false;
        }
        for (int lane = 0; lane < kLanes; ++lane) {
          if (!shadow_block.valid[lane] || occluded[lane]) continue;
          const SurfacePoint& surface = surfaces[lane];
          const Material& material = *context.views[hits[lane].instance].material;
          const double diffuse = std::max(0.0, surface.normal.dot(l));
          double specular = 0.0;
          if (diffuse > 0.0 && material.specular > 0.0) {
            const double cos_half = surface.normal.dot((l + to_eye[lane]).normalized());
            if (cos_half > context.specular_cutoff[hits[lane].instance]) {
              specular = material.specular * Power(cos_half, material.shininess);
            }
          }
          radiance[lane] += (diffuse * albedo[lane] + Eigen::Vector3d::Constant(specular))
                                .cwiseProduct(context.lighting.lights[light].color);
        }
      }
      for (int lane = 0; lane < kLanes; ++lane) {
        if (!block.valid[lane] || hits[lane].instance < 0) continue;
        output.rgb.at<cv::Vec3f>(block.row[lane], block.column[lane]) =
            cv::Vec3f(static_cast<float>(radiance[lane].x()),
                      static_cast<float>(radiance[lane].y()),
                      static_cast<float>(radiance[lane].z()));
      }
    }
  }
  return tile_rays;
}

}  // namespace

struct Renderer::Impl {
  const EmbreeScene& scene;
  RendererOptions options;
  mutable tbb::task_arena arena;

  Impl(const EmbreeScene& scene_in, const RendererOptions& options_in)
      : scene(scene_in),
        options(options_in),
        arena(options_in.thread_count > 0 ? options_in.thread_count
                                           : tbb::task_arena::automatic) {}

  /// Depth of mesh `mesh_index` alone at `cam_from_obj` over the pixel rectangle
  /// [column_begin, column_end) x [row_begin, row_end) of `intrinsics` (which may lie partly
  /// outside the image); returns a CV_32F image of the rectangle's size.
  cv::Mat ObjectDepth(int mesh_index, const Rigid3d& cam_from_obj, const Intrinsics& intrinsics,
                      int column_begin, int row_begin, int column_end, int row_end,
                      bool reference, std::atomic<int64_t>& rays) const {
    cv::Mat depth(std::max(row_end - row_begin, 0), std::max(column_end - column_begin, 0),
                  CV_32F, cv::Scalar(0));
    if (depth.empty()) return depth;
    RTCScene mesh_scene = scene.mesh_handle(mesh_index);
    const Eigen::Matrix3f rotation = cam_from_obj.rotation.transpose().cast<float>();
    const Eigen::Vector3f translation =
        (-(cam_from_obj.rotation.transpose() * cam_from_obj.translation)).cast<float>();
    ForEachTile(column_begin, row_begin, column_end, row_end, reference, arena,
                [&](int x0, int y0, int x1, int y1) {
                  int64_t tile_rays = 0;
                  RayBlock block;
                  Hit hits[kLanes];
                  for (int row = y0; row < y1; row += kBlockHeight) {
                    for (int column = x0; column < x1; column += kBlockWidth) {
                      tile_rays += MakeCameraRays(intrinsics, column, row, x1, y1, &rotation,
                                                  &translation, block);
                      Intersect(mesh_scene, block, hits, reference);
                      for (int lane = 0; lane < kLanes; ++lane) {
                        if (!block.valid[lane] || hits[lane].instance < 0) continue;
                        depth.at<float>(block.row[lane] - row_begin,
                                        block.column[lane] - column_begin) = hits[lane].t;
                      }
                    }
                  }
                  rays += tile_rays;
                });
    return depth;
  }
};

void KeepFreedImageMemory() {
  static std::once_flag once;
  std::call_once(once, [] {
    // glibc serves blocks above its mmap threshold from fresh pages and trims freed memory back
    // to the system, so each frame's 1-4 MB images were page-faulted in anew: measured on the
    // 2-core VM this doubled the CPU time of a render. A fixed threshold keeps them in the heap.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
  });
}

Renderer::Renderer(const EmbreeScene& scene, const RendererOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
  KeepFreedImageMemory();
}

Renderer::~Renderer() = default;

int Renderer::thread_count() const { return impl_->arena.max_concurrency(); }

int64_t Renderer::CastPrimaryRays(const Intrinsics& intrinsics) const {
  intrinsics.Check("", "intrinsics");
  RTCScene top = impl_->scene.top_level_handle();
  std::atomic<int64_t> rays{0};
  ForEachTile(0, 0, intrinsics.width, intrinsics.height, false, impl_->arena,
              [&](int x0, int y0, int x1, int y1) {
                int64_t tile_rays = 0;
                RayBlock block;
                Hit hits[kLanes];
                for (int row = y0; row < y1; row += kBlockHeight) {
                  for (int column = x0; column < x1; column += kBlockWidth) {
                    tile_rays += MakeCameraRays(intrinsics, column, row, x1, y1, nullptr, nullptr, block);
                    Intersect(top, block, hits, false);
                  }
                }
                rays += tile_rays;
              });
  return rays.load();
}

cv::Mat Renderer::RenderObjectDepth(int mesh_index, const Rigid3d& cam_from_obj,
                                    const Intrinsics& intrinsics, bool reference) const {
  intrinsics.Check("", "intrinsics");
  std::atomic<int64_t> rays{0};
  return impl_->ObjectDepth(mesh_index, cam_from_obj, intrinsics, 0, 0, intrinsics.width,
                            intrinsics.height, reference, rays);
}

RenderOutput Renderer::Render(const Intrinsics& intrinsics, const Lighting& lighting,
                              const RenderOptions& options) const {
  intrinsics.Check("", "intrinsics");
  std::vector<Eigen::Vector3d> to_light;  // unit, towards the light
  for (const DirectionalLight& light : lighting.lights) {
    const double norm = light.direction_in_cam.norm();
    if (!(norm > 0.0) || !std::isfinite(norm) || !light.color.allFinite()) {
      throw InputError("", "light direction", "expected a finite non-zero direction");
    }
    to_light.push_back(-light.direction_in_cam / norm);
  }
  const EmbreeScene& scene = impl_->scene;
  RTCScene top = scene.top_level_handle();
  const int width = intrinsics.width, height = intrinsics.height;
  const int row_begin = std::max(0, options.row_begin);
  const int row_end = options.row_end < 0 ? height : std::min(options.row_end, height);

  const std::vector<InstanceView> views = MakeInstanceViews(scene);

  // The tile loop writes every pixel of the rendered rows (misses too), so only the rows
  // outside them need a fill: allocating filled images costs as much as tracing the rays.
  RenderOutput output;
  output.depth.create(height, width, CV_32F);
  output.instance_ids.create(height, width, CV_32S);
  output.incidence_cos.create(height, width, CV_32F);
  const cv::Vec3f background(static_cast<float>(lighting.background.x()),
                             static_cast<float>(lighting.background.y()),
                             static_cast<float>(lighting.background.z()));
  if (options.color) output.rgb.create(height, width, CV_32FC3);
  for (const cv::Range rows : {cv::Range(0, row_begin), cv::Range(row_end, height)}) {
    if (rows.empty()) continue;
    output.depth.rowRange(rows).setTo(0);
    output.instance_ids.rowRange(rows).setTo(-1);
    output.incidence_cos.rowRange(rows).setTo(0);
    if (options.color) output.rgb.rowRange(rows).setTo(cv::Scalar(background[0], background[1], background[2]));
  }
  const std::vector<double> specular_cutoff = SpecularCutoffs(views);
  std::atomic<int64_t> rays{0};
  const bool reference = options.reference;

  const ShadingContext context{intrinsics, top,      views,           to_light, lighting,
                               options,    specular_cutoff, background, reference};
  ForEachTile(0, row_begin, width, row_end, reference, impl_->arena, [&](int x0, int y0, int x1, int y1) {
    rays += ShadeTile(context, x0, y0, x1, y1, output);
  });

  if (options.object_masks) {
    for (int instance = 0; instance < scene.instance_count(); ++instance) {
      const InstanceView& view = views[instance];
      if (view.obj_id <= 0 || !view.visible) continue;
      const CanvasRect canvas = ObjectCanvas(view, intrinsics);
      const cv::Mat alone = impl_->ObjectDepth(
          scene.instance_mesh(instance), Rigid3d(view.rotation, view.translation), intrinsics,
          canvas.column_begin, canvas.row_begin, canvas.column_end, canvas.row_end, reference, rays);
      output.objects.push_back(
          MaskObject(instance, view.obj_id, alone, canvas, output.depth, intrinsics, options.visibility_delta_m));
    }
  }
  output.ray_count = rays.load();
  return output;
}

void RecountValidPixels(std::vector<ObjectRender>& objects, const cv::Mat& depth) {
  for (ObjectRender& object : objects) {
    int count = 0;
    for (int row = 0; row < object.mask.rows; ++row) {
      const uint8_t* mask = object.mask.ptr<uint8_t>(row);
      const float* value = depth.ptr<float>(row);
      for (int column = 0; column < object.mask.cols; ++column) {
        if (mask[column] && value[column] > 0.0f) ++count;
      }
    }
    object.info.px_count_valid = count;
  }
}

}  // namespace rrbench
