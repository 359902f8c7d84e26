#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/core/mesh.h"
#include "dataset/core/rigid3.h"

namespace rrbench {

/// Parameters of a sparse viewpoint model (ICG's region + depth models, Stoiber et al. 2022).
/// All of them are written into the cache header; a cache whose parameters differ is rebuilt.
struct ViewpointModelOptions {
  /// Subdivisions of the icosahedron whose vertices are the view directions:
  /// 0 -> 12, 1 -> 42, 2 -> 162, 3 -> 642 (about 8 degrees apart), 4 -> 2562 views.
  int n_divides = 3;
  /// Distance in metres from the object centre to the virtual camera (at least twice the
  /// bounding radius is used). ICG uses 0.8 m.
  double sphere_radius = 0.8;
  /// Side of the square depth image rendered per view, pixels; the bounding sphere fills 90%.
  int image_size = 200;
  int n_contour_points = 200;  ///< silhouette points with 2D normals per view
  int n_surface_points = 200;  ///< visible surface points with normals per view
  /// Surface samples (uniform by area) from which each view picks its visible points.
  int surface_sample_count = 20000;
  /// Surface points seen more obliquely than this (cosine of the angle between the normal and
  /// the view ray) are not used: their depth is unreliable on real sensors.
  double min_surface_cos = 0.2;
  uint64_t seed = 1;  ///< surface sampling and point selection

  /// Throws InputError naming `source` for a parameter out of range.
  void Check(const std::string& source = "viewpoint_model") const;
  nlohmann::json ToJson() const;
  /// Reads the keys present in `json` over the defaults; rejects unknown keys.
  static ViewpointModelOptions FromJson(const nlohmann::json& json, const std::string& source);
};

/// One view of the sparse model, in the object frame (metres).
struct ModelView {
  Eigen::Vector3d direction_in_obj = Eigen::Vector3d::UnitZ();  ///< unit, centre -> camera
  /// Points on the silhouette seen from this view, with unit normals perpendicular to the view
  /// direction pointing out of the silhouette (from object towards background).
  std::vector<Eigen::Vector3d> contour_points;
  std::vector<Eigen::Vector3d> contour_normals;
  /// For a contour point on a sharp mesh edge, the unit normals of its triangle facing this
  /// view's camera and of the one facing away (both zero on a smooth limb and on a mesh
  /// boundary edge). They tell when the edge stops being a silhouette edge at another pose.
  std::vector<Eigen::Vector3d> contour_front_normals;
  std::vector<Eigen::Vector3d> contour_back_normals;
  /// Visible surface points with their outward unit surface normals.
  std::vector<Eigen::Vector3d> surface_points;
  std::vector<Eigen::Vector3d> surface_normals;

  /// Whether contour point `i` still lies on a silhouette edge seen from `camera_in_obj`:
  /// always true on a smooth limb (whose silhouette moves little with the view) and on a
  /// boundary edge; on a sharp
  /// edge, true while one triangle faces the camera and the other faces away. A face seen
  /// nearly edge-on can face the other way at the pose being refined than at this view; its
  /// edge is then inside the silhouette, and a contour line there would bias the pose.
  bool IsSilhouetteFrom(size_t i, const Eigen::Vector3d& camera_in_obj) const;
};

/// A precomputed sparse viewpoint model of one mesh: the tracker looks up the view closest to
/// its current viewing direction instead of rendering per iteration.
class ViewpointModel {
 public:
  /// Renders every view of `mesh` (Embree, `thread_count` threads; 0 = all) and extracts its
  /// points. Points and normals are returned at the cache's float precision, so that a built
  /// model and its loaded copy are the same numbers (and track the same).
  /// Precondition: options.Check() passes and the mesh passes Mesh::Check.
  static ViewpointModel Build(const Mesh& mesh, const ViewpointModelOptions& options,
                              int thread_count = 1);

  /// Reads `path`; returns nothing (a value, not an error) when the file is missing, truncated,
  /// or its header differs in format version, mesh hash or any parameter.
  static std::optional<ViewpointModel> Load(const std::filesystem::path& path, uint64_t mesh_hash,
                                            const ViewpointModelOptions& options);

  /// Writes the model with its header atomically. Throws InputError when it cannot be written.
  void Save(const std::filesystem::path& path) const;

  /// The index of the view whose direction is closest to `direction_in_obj` (any length > 0):
  /// a dot-product scan, as ICG's GetClosestView.
  int ClosestViewIndex(const Eigen::Vector3d& direction_in_obj) const;
  const ModelView& ClosestView(const Eigen::Vector3d& direction_in_obj) const {
    return views_[ClosestViewIndex(direction_in_obj)];
  }

  const std::vector<ModelView>& views() const { return views_; }
  const ViewpointModelOptions& options() const { return options_; }
  uint64_t mesh_hash() const { return mesh_hash_; }
  /// The point the virtual cameras looked at (bounding-box centre), object frame.
  const Eigen::Vector3d& center_in_obj() const { return center_in_obj_; }
  /// Bounding-sphere radius about center_in_obj, metres.
  double bounding_radius() const { return bounding_radius_; }

  /// Version of the file layout; bump it when the layout or the extraction changes.
  static constexpr uint32_t kFormatVersion = 3;

 private:
  /// The cache file's bytes (header and views; points and normals as floats).
  std::string Serialize() const;
  /// Reads what Serialize wrote; nothing when `bytes` are truncated or their header differs.
  static std::optional<ViewpointModel> Parse(const std::string& bytes, uint64_t mesh_hash,
                                             const ViewpointModelOptions& options);

  ViewpointModelOptions options_;
  uint64_t mesh_hash_ = 0;
  Eigen::Vector3d center_in_obj_ = Eigen::Vector3d::Zero();
  double bounding_radius_ = 0.0;
  std::vector<ModelView> views_;
};

/// Loads the model cached at `cache_path` when its header matches `mesh` and `options`,
/// otherwise builds it and writes the cache. `built` (optional) tells which happened.
ViewpointModel LoadOrBuildViewpointModel(const Mesh& mesh, const ViewpointModelOptions& options,
                                         const std::filesystem::path& cache_path,
                                         bool* built = nullptr, int thread_count = 1);

/// FNV-1a 64-bit hash of the mesh geometry (vertex coordinates and triangle indices).
uint64_t MeshHash(const Mesh& mesh);

/// Unit vertices of an icosahedron subdivided `n_divides` times (10 * 4^n + 2 of them).
std::vector<Eigen::Vector3d> GeodesicSphere(int n_divides);

/// `cam_from_obj` of a camera at `center_in_obj + distance * direction_in_obj` looking at
/// `center_in_obj` (OpenCV frame: z forward), with a deterministic roll.
Rigid3d LookAtCamera(const Eigen::Vector3d& center_in_obj, const Eigen::Vector3d& direction_in_obj,
                     double distance);

}  // namespace rrbench
