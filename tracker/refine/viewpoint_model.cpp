#include "tracker/refine/viewpoint_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "dataset/core/atomic_file.h"
#include "dataset/render/embree_scene.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "dataset/core/random.h"
#include "dataset/render/renderer.h"
#include "dataset/core/surface_sampling.h"

namespace rrbench {
namespace {

constexpr char kMagic[8] = {'R', 'R', 'B', 'V', 'P', 'M', 'D', 'L'};

/// Appends raw bytes of trivially copyable values.
class ByteWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void PutVectors(const std::vector<Eigen::Vector3d>& vectors) {
    Put(static_cast<uint32_t>(vectors.size()));
    for (const Eigen::Vector3d& v : vectors) {
      for (int i = 0; i < 3; ++i) Put(static_cast<float>(v[i]));
    }
  }
  void PutString(const std::string& text) {
    Put(static_cast<uint32_t>(text.size()));
    bytes_.append(text);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads what ByteWriter wrote; every read reports failure instead of reading past the end.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  bool Get(T& value) {
    if (offset_ + sizeof(T) > bytes_.size()) return false;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return true;
  }
  bool GetVectors(std::vector<Eigen::Vector3d>& vectors) {
    uint32_t count = 0;
    if (!Get(count) || offset_ + size_t{count} * 3 * sizeof(float) > bytes_.size()) return false;
    vectors.resize(count);
    for (Eigen::Vector3d& v : vectors) {
      float x = 0, y = 0, z = 0;
      Get(x), Get(y), Get(z);
      v = Eigen::Vector3d(x, y, z);
    }
    return true;
  }
  bool GetString(std::string& text) {
    uint32_t size = 0;
    if (!Get(size) || offset_ + size > bytes_.size()) return false;
    text.assign(bytes_.data() + offset_, size);
    offset_ += size;
    return true;
  }
  bool AtEnd() const { return offset_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  size_t offset_ = 0;
};

void HashBytes(uint64_t& hash, const void* data, size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;
  }
}

/// Picks `count` distinct indices of [0, size) (all when size <= count), in increasing order.
std::vector<int> ChooseIndices(int size, int count, Rng& rng) {
  std::vector<int> indices(size);
  for (int i = 0; i < size; ++i) indices[i] = i;
  if (size <= count) return indices;
  for (int i = 0; i < count; ++i) {
    const int j = static_cast<int>(rng.UniformInt(i, size - 1));
    std::swap(indices[i], indices[j]);
  }
  indices.resize(count);
  std::sort(indices.begin(), indices.end());
  return indices;
}

/// An edge of the mesh with the one or two triangles on it (-1 for a border edge).
struct MeshEdge {
  int vertices[2];
  int triangles[2];
  bool smooth = false;  ///< two triangles whose normals are less than 30 degrees apart
};

/// Edges by vertex position, so that flat-shaded meshes (duplicated vertices per face, as
/// MakeBox) still connect their faces.
std::vector<MeshEdge> MeshEdges(const Mesh& mesh) {
  std::map<std::tuple<double, double, double>, int> unique;
  std::vector<int> canonical(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    canonical[i] = unique.emplace(std::make_tuple(v.x(), v.y(), v.z()), static_cast<int>(i)).first->second;
  }
  std::map<std::pair<int, int>, int> index;
  std::vector<MeshEdge> edges;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      const int a = canonical[mesh.triangles[t][corner]];
      const int b = canonical[mesh.triangles[t][(corner + 1) % 3]];
      if (a == b) continue;
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto found = index.find(key);
      if (found == index.end()) {
        index[key] = static_cast<int>(edges.size());
        edges.push_back({{key.first, key.second}, {static_cast<int>(t), -1}, false});
      } else if (edges[found->second].triangles[1] < 0) {
        edges[found->second].triangles[1] = static_cast<int>(t);
      }
    }
  }
  for (MeshEdge& edge : edges) {
    if (edge.triangles[1] < 0) continue;
    Eigen::Vector3d normals[2];
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3i& t = mesh.triangles[edge.triangles[side]];
      normals[side] = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    }
    const double norms = normals[0].norm() * normals[1].norm();
    edge.smooth = norms > 0.0 && normals[0].dot(normals[1]) > std::cos(M_PI / 6.0) * norms;
  }
  return edges;
}

/// A contour point of one view before the view's subset is chosen.
struct ContourCandidate {
  Eigen::Vector3d point_in_obj;
  Eigen::Vector2d normal;
  Eigen::Vector3d front_normal, back_normal;  // zero on a smooth limb
};

/// The contour candidates of the view `cam_from_obj` rendered as `depth` (object alone, size x size).
std::vector<ContourCandidate> ContourCandidates(const Mesh& mesh, const std::vector<MeshEdge>& edges,
                                                const std::vector<Eigen::Vector3d>& triangle_normals,
                                                const Rigid3d& cam_from_obj, const Intrinsics& intrinsics,
                                                const cv::Mat& depth) {
  const int size = intrinsics.width;
  const Eigen::Matrix3d obj_from_cam_rotation = cam_from_obj.rotation.transpose();
  cv::Mat mask;
  cv::compare(depth, 0.0, mask, cv::CMP_GT);
  // Contour: points on the mesh's silhouette edges (between a triangle facing the camera and
  // one facing away) whose projection lies on the boundary of the rendered mask, so they are
  // exact 3D edge points that project correctly from neighbouring viewpoints too. The outward
  // normal is perpendicular to the projected edge, on the side where the blurred mask falls.
  cv::Mat boundary(size, size, CV_8U, cv::Scalar(0));
  for (int y = 1; y < size - 1; ++y) {
    for (int x = 1; x < size - 1; ++x) {
      if (mask.at<uchar>(y, x) &&
          !(mask.at<uchar>(y - 1, x) && mask.at<uchar>(y + 1, x) && mask.at<uchar>(y, x - 1) &&
            mask.at<uchar>(y, x + 1))) {
        boundary.at<uchar>(y, x) = 255;
      }
    }
  }
  cv::dilate(boundary, boundary, cv::Mat::ones(3, 3, CV_8U));
  cv::Mat soft;
  mask.convertTo(soft, CV_32F, 1.0 / 255.0);
  cv::GaussianBlur(soft, soft, cv::Size(7, 7), 1.5);
  cv::Mat gradient_x, gradient_y;
  cv::Sobel(soft, gradient_x, CV_32F, 1, 0, 3);
  cv::Sobel(soft, gradient_y, CV_32F, 0, 1, 3);
  const Eigen::Vector3d camera_in_obj = -(obj_from_cam_rotation * cam_from_obj.translation);
  std::vector<char> facing(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    facing[t] = triangle_normals[t].dot(camera_in_obj - mesh.vertices[mesh.triangles[t][0]]) > 0.0;
  }
  std::vector<ContourCandidate> contour;
  for (const MeshEdge& edge : edges) {
    if (edge.triangles[1] >= 0 && facing[edge.triangles[0]] == facing[edge.triangles[1]]) continue;
    const Eigen::Vector3d a = mesh.vertices[edge.vertices[0]], b = mesh.vertices[edge.vertices[1]];
    const Eigen::Vector3d a_in_cam = cam_from_obj * a, b_in_cam = cam_from_obj * b;
    const Eigen::Vector2d pa = intrinsics.Project(a_in_cam), pb = intrinsics.Project(b_in_cam);
    const double length_px = (pb - pa).norm();
    if (length_px < 1e-6) continue;
    Eigen::Vector2d perpendicular((pb - pa).y() / length_px, -(pb - pa).x() / length_px);
    const int samples_on_edge = std::max(1, static_cast<int>(std::ceil(length_px)));
    for (int i = 0; i < samples_on_edge; ++i) {
      const double f = (i + 0.5) / samples_on_edge;
      const Eigen::Vector2d p = pa + f * (pb - pa);
      const int x = static_cast<int>(std::floor(p.x() + 0.5));
      const int y = static_cast<int>(std::floor(p.y() + 0.5));
      if (x < 1 || y < 1 || x >= size - 1 || y >= size - 1 || !boundary.at<uchar>(y, x)) continue;
      const Eigen::Vector3d point_in_cam = a_in_cam + f * (b_in_cam - a_in_cam);
      // Visibility against the rendered depth around the point. On a smooth limb (a small
      // dihedral angle) the visible edge is farther than its inner neighbours, so it is tested
      // against the farthest of them. A sharp edge must be as near as the nearest: that keeps
      // the near edges of a face seen at a grazing angle and drops its far edge, whose strip
      // of darkly shaded pixels the colour model separates poorly from the background.
      double nearest = 1e30, farthest = 0.0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const double z = depth.at<float>(y + dy, x + dx);
          if (z <= 0.0) continue;
          nearest = std::min(nearest, z);
          farthest = std::max(farthest, z);
        }
      }
      const double pixel_size = point_in_cam.z() / intrinsics.fx;
      const double reference = edge.smooth ? farthest : nearest;
      if (farthest <= 0.0 || point_in_cam.z() > reference + 3.0 * pixel_size + 1e-4) continue;
      const Eigen::Vector2d outward(-gradient_x.at<float>(y, x), -gradient_y.at<float>(y, x));
      if (outward.norm() < 1e-3) continue;
      // Only edges that run along the silhouette: their normal agrees with the mask's.
      const double agreement = perpendicular.dot(outward.normalized());
      if (std::abs(agreement) < 0.7) continue;
      Eigen::Vector3d front_normal = Eigen::Vector3d::Zero(), back_normal = Eigen::Vector3d::Zero();
      if (!edge.smooth && edge.triangles[1] >= 0) {
        const int front = facing[edge.triangles[0]] ? 0 : 1;
        front_normal = triangle_normals[edge.triangles[front]];
        back_normal = triangle_normals[edge.triangles[1 - front]];
      }
      contour.push_back({a + f * (b - a), agreement > 0 ? perpendicular : Eigen::Vector2d(-perpendicular),
                         front_normal, back_normal});
    }
  }
  return contour;
}

/// Indices of the surface samples that face the camera of `cam_from_obj` and are not hidden in
/// its rendered `depth`.
std::vector<int> VisibleSurfaceSamples(const SurfaceSamples& samples, const Rigid3d& cam_from_obj,
                                       const Intrinsics& intrinsics, const cv::Mat& depth,
                                       const ViewpointModelOptions& options) {
  const int size = intrinsics.width;
  std::vector<int> visible;
  for (size_t i = 0; i < samples.points.size(); ++i) {
    const Eigen::Vector3d point_in_cam = cam_from_obj * samples.points[i];
    const Eigen::Vector3d normal_in_cam = cam_from_obj.rotation * samples.normals[i];
    const double cos_view = -normal_in_cam.dot(point_in_cam.normalized());
    if (cos_view < options.min_surface_cos) continue;
    const Eigen::Vector2d pixel = intrinsics.Project(point_in_cam);
    const int x = static_cast<int>(std::floor(pixel.x() + 0.5));
    const int y = static_cast<int>(std::floor(pixel.y() + 0.5));
    if (x < 0 || y < 0 || x >= size || y >= size) continue;
    const float rendered = depth.at<float>(y, x);
    const double pixel_size = point_in_cam.z() / intrinsics.fx;
    const double tolerance = 1e-4 + 2.0 * pixel_size / cos_view;
    if (rendered <= 0.0f || point_in_cam.z() > rendered + tolerance) continue;
    visible.push_back(static_cast<int>(i));
  }
  return visible;
}

}  // namespace

void ViewpointModelOptions::Check(const std::string& source) const {
  if (n_divides < 0 || n_divides > 5) throw InputError(source, "n_divides", "expected 0 to 5");
  if (!(sphere_radius > 0.0) || !std::isfinite(sphere_radius)) {
    throw InputError(source, "sphere_radius", "expected a positive number of metres");
  }
  if (image_size < 32 || image_size > 4096) {
    throw InputError(source, "image_size", "expected 32 to 4096 pixels");
  }
  if (n_contour_points < 1) throw InputError(source, "n_contour_points", "expected at least 1");
  if (n_surface_points < 1) throw InputError(source, "n_surface_points", "expected at least 1");
  if (surface_sample_count < n_surface_points) {
    throw InputError(source, "surface_sample_count", "expected at least n_surface_points");
  }
  if (!(min_surface_cos >= 0.0 && min_surface_cos < 1.0)) {
    throw InputError(source, "min_surface_cos", "expected a number in [0, 1)");
  }
}

ViewpointModelOptions ViewpointModelOptions::FromJson(const nlohmann::json& json,
                                                    const std::string& source) {
  const JsonReader reader(json, source);
  reader.ExpectObject();
  reader.RejectUnknownKeys({"n_divides", "sphere_radius", "image_size", "n_contour_points",
                            "n_surface_points", "surface_sample_count", "min_surface_cos", "seed"});
  ViewpointModelOptions o;
  reader.Read("n_divides", o.n_divides);
  reader.Read("sphere_radius", o.sphere_radius);
  reader.Read("image_size", o.image_size);
  reader.Read("n_contour_points", o.n_contour_points);
  reader.Read("n_surface_points", o.n_surface_points);
  reader.Read("surface_sample_count", o.surface_sample_count);
  reader.Read("min_surface_cos", o.min_surface_cos);
  reader.Read("seed", o.seed);
  o.Check(source);
  return o;
}

nlohmann::json ViewpointModelOptions::ToJson() const {
  return {{"n_divides", n_divides},
          {"sphere_radius", sphere_radius},
          {"image_size", image_size},
          {"n_contour_points", n_contour_points},
          {"n_surface_points", n_surface_points},
          {"surface_sample_count", surface_sample_count},
          {"min_surface_cos", min_surface_cos},
          {"seed", seed}};
}

uint64_t MeshHash(const Mesh& mesh) {
  uint64_t hash = 14695981039346656037ull;
  const uint64_t vertex_count = mesh.vertices.size(), triangle_count = mesh.triangles.size();
  HashBytes(hash, &vertex_count, sizeof(vertex_count));
  HashBytes(hash, &triangle_count, sizeof(triangle_count));
  for (const Eigen::Vector3d& v : mesh.vertices) HashBytes(hash, v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3i& t : mesh.triangles) HashBytes(hash, t.data(), 3 * sizeof(int));
  return hash;
}

std::vector<Eigen::Vector3d> GeodesicSphere(int n_divides) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> vertices = {
      {-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
      {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (Eigen::Vector3d& v : vertices) v.normalize();
  std::vector<Eigen::Vector3i> faces = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int divide = 0; divide < n_divides; ++divide) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      vertices.push_back((vertices[a] + vertices[b]).normalized());
      return midpoints[key] = static_cast<int>(vertices.size()) - 1;
    };
    std::vector<Eigen::Vector3i> finer;
    finer.reserve(faces.size() * 4);
    for (const Eigen::Vector3i& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }
  return vertices;
}

Rigid3d LookAtCamera(const Eigen::Vector3d& center_in_obj, const Eigen::Vector3d& direction_in_obj,
                     double distance) {
  const Eigen::Vector3d forward = -direction_in_obj.normalized();  // camera z in the object frame
  Eigen::Vector3d helper = Eigen::Vector3d::UnitZ();
  if (std::abs(forward.dot(helper)) > 0.9) helper = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d right = forward.cross(helper).normalized();  // camera x
  const Eigen::Vector3d down = forward.cross(right);                 // camera y
  Eigen::Matrix3d cam_from_obj_rotation;
  cam_from_obj_rotation.row(0) = right.transpose();
  cam_from_obj_rotation.row(1) = down.transpose();
  cam_from_obj_rotation.row(2) = forward.transpose();
  const Eigen::Vector3d camera_in_obj = center_in_obj + distance * direction_in_obj.normalized();
  return Rigid3d(cam_from_obj_rotation, -(cam_from_obj_rotation * camera_in_obj));
}

ViewpointModel ViewpointModel::Build(const Mesh& mesh, const ViewpointModelOptions& options,
                                     int thread_count) {
  options.Check();
  ViewpointModel model;
  model.options_ = options;
  model.mesh_hash_ = MeshHash(mesh);
  const Eigen::AlignedBox3d box = BoundingBox(mesh.vertices);
  model.center_in_obj_ = box.center();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    model.bounding_radius_ = std::max(model.bounding_radius_, (v - model.center_in_obj_).norm());
  }
  const double radius = std::max(model.bounding_radius_, 1e-6);
  const double distance = std::max(options.sphere_radius, 2.0 * radius);
  const int size = options.image_size;
  Intrinsics intrinsics;
  intrinsics.width = intrinsics.height = size;
  intrinsics.cx = intrinsics.cy = 0.5 * (size - 1);
  intrinsics.fx = intrinsics.fy =
      0.45 * size * std::sqrt(distance * distance - radius * radius) / radius;

  EmbreeSceneOptions scene_options;
  scene_options.thread_count = thread_count;
  EmbreeScene scene(scene_options);
  const int mesh_index = scene.AddMesh(mesh, "viewpoint model mesh");
  RendererOptions renderer_options;
  renderer_options.thread_count = thread_count;
  const Renderer renderer(scene, renderer_options);

  const std::vector<MeshEdge> edges = MeshEdges(mesh);
  std::vector<Eigen::Vector3d> triangle_normals(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d normal = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                                       .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    const double norm = normal.norm();
    triangle_normals[t] = norm > 0.0 ? Eigen::Vector3d(normal / norm) : Eigen::Vector3d::Zero();
  }
  const SurfaceSamples samples = SampleSurface(mesh, options.surface_sample_count, options.seed);
  Rng rng(DeriveSeed(options.seed, 1));
  const std::vector<Eigen::Vector3d> directions = GeodesicSphere(options.n_divides);
  model.views_.reserve(directions.size());
  for (const Eigen::Vector3d& direction : directions) {
    ModelView view;
    view.direction_in_obj = direction;
    const Rigid3d cam_from_obj = LookAtCamera(model.center_in_obj_, direction, distance);
    const Eigen::Matrix3d obj_from_cam_rotation = cam_from_obj.rotation.transpose();
    const cv::Mat depth = renderer.RenderObjectDepth(mesh_index, cam_from_obj, intrinsics);

    const std::vector<ContourCandidate> contour =
        ContourCandidates(mesh, edges, triangle_normals, cam_from_obj, intrinsics, depth);
    for (int index : ChooseIndices(static_cast<int>(contour.size()), options.n_contour_points, rng)) {
      const ContourCandidate& c = contour[index];
      view.contour_points.push_back(c.point_in_obj);
      view.contour_normals.push_back(obj_from_cam_rotation *
                                     Eigen::Vector3d(c.normal.x(), c.normal.y(), 0.0));
      view.contour_front_normals.push_back(c.front_normal);
      view.contour_back_normals.push_back(c.back_normal);
    }

    const std::vector<int> visible = VisibleSurfaceSamples(samples, cam_from_obj, intrinsics, depth, options);
    for (int index : ChooseIndices(static_cast<int>(visible.size()), options.n_surface_points, rng)) {
      view.surface_points.push_back(samples.points[visible[index]]);
      view.surface_normals.push_back(samples.normals[visible[index]]);
    }
    model.views_.push_back(std::move(view));
  }
  // The cache holds points and normals as floats. The built model is what a load of its cache
  // reads, through the same bytes, so that tracking does not depend on whether the cache existed.
  // (Rounding each coordinate through a float in place is not enough: GCC 12.2's -O2/-O3 SLP
  // vectorizer drops that round trip for pairs of coordinates.)
  std::optional<ViewpointModel> stored = Parse(model.Serialize(), model.mesh_hash_, options);
  if (!stored) throw std::logic_error("ViewpointModel::Build: the model does not read back from its bytes");
  return std::move(*stored);
}

int ViewpointModel::ClosestViewIndex(const Eigen::Vector3d& direction_in_obj) const {
  int best = 0;
  double best_dot = -2.0;
  for (size_t i = 0; i < views_.size(); ++i) {
    const double dot = views_[i].direction_in_obj.dot(direction_in_obj);
    if (dot > best_dot) {
      best_dot = dot;
      best = static_cast<int>(i);
    }
  }
  return best;
}

bool ModelView::IsSilhouetteFrom(size_t i, const Eigen::Vector3d& camera_in_obj) const {
  const Eigen::Vector3d to_camera = camera_in_obj - contour_points[i];
  const Eigen::Vector3d& front = contour_front_normals[i];
  if (front.isZero()) return true;
  return front.dot(to_camera) > 0.0 && contour_back_normals[i].dot(to_camera) <= 0.0;
}

void ViewpointModel::Save(const std::filesystem::path& path) const { WriteFileAtomically(path, Serialize()); }

std::string ViewpointModel::Serialize() const {
  ByteWriter writer;
  for (char c : kMagic) writer.Put(c);
  writer.Put(kFormatVersion);
  writer.Put(mesh_hash_);
  writer.PutString(options_.ToJson().dump());
  for (int i = 0; i < 3; ++i) writer.Put(center_in_obj_[i]);
  writer.Put(bounding_radius_);
  writer.Put(static_cast<uint32_t>(views_.size()));
  for (const ModelView& view : views_) {
    for (int i = 0; i < 3; ++i) writer.Put(view.direction_in_obj[i]);
    writer.PutVectors(view.contour_points);
    writer.PutVectors(view.contour_normals);
    writer.PutVectors(view.contour_front_normals);
    writer.PutVectors(view.contour_back_normals);
    writer.PutVectors(view.surface_points);
    writer.PutVectors(view.surface_normals);
  }
  return writer.bytes();
}

std::optional<ViewpointModel> ViewpointModel::Load(const std::filesystem::path& path,
                                                   uint64_t mesh_hash,
                                                   const ViewpointModelOptions& options) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return std::nullopt;
  std::string bytes;
  try {
    bytes = ReadFileToString(path);
  } catch (const InputError&) {
    return std::nullopt;
  }
  return Parse(bytes, mesh_hash, options);
}

std::optional<ViewpointModel> ViewpointModel::Parse(const std::string& bytes, uint64_t mesh_hash,
                                                    const ViewpointModelOptions& options) {
  ByteReader reader(bytes);
  for (char expected : kMagic) {
    char c = 0;
    if (!reader.Get(c) || c != expected) return std::nullopt;
  }
  uint32_t version = 0;
  uint64_t hash = 0;
  std::string parameters;
  if (!reader.Get(version) || version != kFormatVersion) return std::nullopt;
  if (!reader.Get(hash) || hash != mesh_hash) return std::nullopt;
  if (!reader.GetString(parameters) || parameters != options.ToJson().dump()) return std::nullopt;
  ViewpointModel model;
  model.options_ = options;
  model.mesh_hash_ = hash;
  for (int i = 0; i < 3; ++i) {
    if (!reader.Get(model.center_in_obj_[i])) return std::nullopt;
  }
  uint32_t view_count = 0;
  if (!reader.Get(model.bounding_radius_) || !reader.Get(view_count)) return std::nullopt;
  if (view_count != GeodesicSphere(options.n_divides).size()) return std::nullopt;
  model.views_.resize(view_count);
  for (ModelView& view : model.views_) {
    for (int i = 0; i < 3; ++i) {
      if (!reader.Get(view.direction_in_obj[i])) return std::nullopt;
    }
    if (!reader.GetVectors(view.contour_points) || !reader.GetVectors(view.contour_normals) ||
        !reader.GetVectors(view.contour_front_normals) ||
        !reader.GetVectors(view.contour_back_normals) ||
        !reader.GetVectors(view.surface_points) || !reader.GetVectors(view.surface_normals) ||
        view.contour_points.size() != view.contour_normals.size() ||
        view.contour_points.size() != view.contour_front_normals.size() ||
        view.contour_points.size() != view.contour_back_normals.size() ||
        view.surface_points.size() != view.surface_normals.size()) {
      return std::nullopt;
    }
  }
  if (!reader.AtEnd()) return std::nullopt;
  return model;
}

ViewpointModel LoadOrBuildViewpointModel(const Mesh& mesh, const ViewpointModelOptions& options,
                                         const std::filesystem::path& cache_path, bool* built,
                                         int thread_count) {
  options.Check();
  std::optional<ViewpointModel> cached = ViewpointModel::Load(cache_path, MeshHash(mesh), options);
  if (built) *built = !cached.has_value();
  if (cached) return std::move(*cached);
  ViewpointModel model = ViewpointModel::Build(mesh, options, thread_count);
  model.Save(cache_path);
  return model;
}

}  // namespace rrbench
