#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dataset/render/material.h"
#include "dataset/core/mesh.h"
#include "dataset/core/rigid3.h"

struct RTCSceneTy;
struct RTCDeviceTy;

namespace rrbench {

/// Options of an EmbreeScene.
struct EmbreeSceneOptions {
  /// Threads Embree may use for BVH builds; 0 = all hardware threads.
  int thread_count = 0;
  /// RTC_SCENE_FLAG_ROBUST on the mesh BVHs: watertight triangle tests, so that a ray through a
  /// shared edge or vertex never slips between two triangles (exact silhouettes and masks).
  bool robust = true;
};

/// A RAII wrapper over an Embree 3 device and a two-level scene, in the camera frame.
///
/// Each mesh is built once into its own BVH (float vertices, RTC_BUILD_QUALITY_HIGH); objects
/// are instances of those meshes. A frame only calls SetPose for each instance and Commit, which
/// rebuilds the small top-level BVH over the instances and nothing else. Instances are numbered
/// 0, 1, ... in the order they are added; Embree's instance id of a hit is that number.
/// Embree errors throw std::runtime_error (InputError for bad meshes). Not copyable; movable.
/// Thread safety: SetPose / SetVisible / Commit must not run while a render reads the scene.
class EmbreeScene {
 public:
  explicit EmbreeScene(const EmbreeSceneOptions& options = {});
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Checks the mesh (Mesh::Check naming `source`; InputError for no triangles, non-finite
  /// vertices, bad indices), copies it and builds its BVH. Returns the mesh index.
  int AddMesh(const Mesh& mesh, const std::string& source);

  /// Adds an instance of mesh `mesh_index` with the identity pose. `obj_id` > 0 marks a
  /// ground-truth object (it gets masks and a GtInfo); `obj_id` <= 0 is background (floor,
  /// walls, a robot arm) that only occludes and is drawn. Returns the instance id.
  int AddInstance(int mesh_index, int obj_id, const Material& material = {});

  /// Sets `cam_from_obj` (metres) of an instance; takes effect at the next Commit.
  void SetPose(int instance, const Rigid3d& cam_from_obj);
  /// Hides or shows an instance; takes effect at the next Commit.
  void SetVisible(int instance, bool visible);
  /// Commits changed instances and rebuilds the top-level BVH.
  void Commit();

  int mesh_count() const;
  int instance_count() const;
  const Mesh& mesh(int mesh_index) const;
  /// Unit normals of the mesh's triangles in the object frame (from the winding; (0, 0, 1) for
  /// a degenerate triangle), computed once by AddMesh for the renderer.
  const std::vector<Eigen::Vector3d>& face_normals(int mesh_index) const;
  /// 1 for a triangle whose vertex normals differ from its face normal (smooth shading
  /// interpolates them), 0 for a flat one (the renderer skips the interpolation).
  const std::vector<uint8_t>& smooth_faces(int mesh_index) const;
  int instance_mesh(int instance) const;
  int instance_obj_id(int instance) const;
  bool instance_visible(int instance) const;
  const Material& instance_material(int instance) const;
  /// The pose last set (what the BVH holds after Commit).
  const Rigid3d& instance_pose(int instance) const;

  /// Native handles for the renderer: the committed top-level scene (camera frame) and the
  /// object-frame scene of one mesh.
  RTCSceneTy* top_level_handle() const;
  RTCSceneTy* mesh_handle(int mesh_index) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rrbench
