#include "dataset/render/embree_scene.h"

#include <embree3/rtcore.h>

#include <stdexcept>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

void ThrowOnEmbreeError(void* /*user*/, RTCError code, const char* message) {
  if (code == RTC_ERROR_NONE) return;
  throw std::runtime_error(std::string("Embree error ") + std::to_string(static_cast<int>(code)) +
                           ": " + (message ? message : ""));
}

struct MeshEntry {
  Mesh mesh;
  std::vector<Eigen::Vector3d> face_normals;
  std::vector<uint8_t> smooth_faces;
  RTCScene scene = nullptr;
};

struct InstanceEntry {
  int mesh_index = 0;
  int obj_id = 0;
  Material material;
  Rigid3d cam_from_obj;
  bool visible = true;
  bool dirty = true;
  RTCGeometry geometry = nullptr;
};

}  // namespace

struct EmbreeScene::Impl {
  EmbreeSceneOptions options;
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<MeshEntry> meshes;
  std::vector<InstanceEntry> instances;
  bool top_dirty = true;

  ~Impl() {
    for (InstanceEntry& instance : instances) {
      if (instance.geometry) rtcReleaseGeometry(instance.geometry);
    }
    for (MeshEntry& mesh : meshes) {
      if (mesh.scene) rtcReleaseScene(mesh.scene);
    }
    if (top) rtcReleaseScene(top);
    if (device) rtcReleaseDevice(device);
  }
  void CheckInstance(int instance) const {
    if (instance < 0 || instance >= static_cast<int>(instances.size())) {
      throw std::out_of_range("EmbreeScene: no instance " + std::to_string(instance));
    }
  }
  void CheckMesh(int mesh_index) const {
    if (mesh_index < 0 || mesh_index >= static_cast<int>(meshes.size())) {
      throw std::out_of_range("EmbreeScene: no mesh " + std::to_string(mesh_index));
    }
  }
};

EmbreeScene::EmbreeScene(const EmbreeSceneOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  const std::string config =
      options.thread_count > 0 ? "threads=" + std::to_string(options.thread_count) : "";
  impl_->device = rtcNewDevice(config.c_str());
  if (!impl_->device) {
    throw std::runtime_error("Embree: cannot create a device (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(impl_->device, ThrowOnEmbreeError, nullptr);
  impl_->top = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->top, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(impl_->top, RTC_BUILD_QUALITY_LOW);
}

EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

int EmbreeScene::AddMesh(const Mesh& mesh, const std::string& source) {
  mesh.Check(source);
  MeshEntry entry;
  entry.mesh = mesh;
  if (entry.mesh.normals.empty()) ComputeVertexNormals(entry.mesh);
  entry.face_normals.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[triangle[0]];
    const Eigen::Vector3d normal =
        (mesh.vertices[triangle[1]] - a).cross(mesh.vertices[triangle[2]] - a);
    const double norm = normal.norm();
    entry.face_normals.push_back(norm > 0.0 ? Eigen::Vector3d(normal / norm)
                                            : Eigen::Vector3d::UnitZ());
    bool smooth = false;
    for (int k = 0; k < 3; ++k) {
      smooth |= (entry.mesh.normals[triangle[k]] - entry.face_normals.back()).norm() > 1e-9;
    }
    entry.smooth_faces.push_back(smooth ? 1 : 0);
  }
  entry.scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(entry.scene,
                   impl_->options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(entry.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
      mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(entry.scene, geometry, 0);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(entry.scene);
  impl_->meshes.push_back(std::move(entry));
  return static_cast<int>(impl_->meshes.size()) - 1;
}

int EmbreeScene::AddInstance(int mesh_index, int obj_id, const Material& material) {
  impl_->CheckMesh(mesh_index);
  material.Check("instance of mesh " + std::to_string(mesh_index));
  InstanceEntry entry;
  entry.mesh_index = mesh_index;
  entry.obj_id = obj_id;
  entry.material = material;
  entry.geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(entry.geometry, impl_->meshes[mesh_index].scene);
  rtcSetGeometryTimeStepCount(entry.geometry, 1);
  const unsigned id = static_cast<unsigned>(impl_->instances.size());
  rtcAttachGeometryByID(impl_->top, entry.geometry, id);
  impl_->instances.push_back(std::move(entry));
  impl_->top_dirty = true;
  return static_cast<int>(id);
}

void EmbreeScene::SetPose(int instance, const Rigid3d& cam_from_obj) {
  impl_->CheckInstance(instance);
  if (!cam_from_obj.rotation.allFinite() || !cam_from_obj.translation.allFinite()) {
    throw InputError("", "pose of instance " + std::to_string(instance),
                     "expected a finite transform");
  }
  InstanceEntry& entry = impl_->instances[instance];
  entry.cam_from_obj = cam_from_obj;
  entry.dirty = true;
  impl_->top_dirty = true;
}

void EmbreeScene::SetVisible(int instance, bool visible) {
  impl_->CheckInstance(instance);
  InstanceEntry& entry = impl_->instances[instance];
  if (entry.visible == visible) return;
  entry.visible = visible;
  entry.dirty = true;
  impl_->top_dirty = true;
}

void EmbreeScene::Commit() {
  if (!impl_->top_dirty) return;
  for (InstanceEntry& entry : impl_->instances) {
    if (!entry.dirty) continue;
    float matrix[12];  // column-major 3x4
    for (int column = 0; column < 3; ++column) {
      for (int row = 0; row < 3; ++row) {
        matrix[3 * column + row] = static_cast<float>(entry.cam_from_obj.rotation(row, column));
      }
    }
    for (int row = 0; row < 3; ++row) {
      matrix[9 + row] = static_cast<float>(entry.cam_from_obj.translation[row]);
    }
    rtcSetGeometryTransform(entry.geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, matrix);
    if (entry.visible) {
      rtcEnableGeometry(entry.geometry);
    } else {
      rtcDisableGeometry(entry.geometry);
    }
    rtcCommitGeometry(entry.geometry);
    entry.dirty = false;
  }
  rtcCommitScene(impl_->top);
  impl_->top_dirty = false;
}

int EmbreeScene::mesh_count() const { return static_cast<int>(impl_->meshes.size()); }
int EmbreeScene::instance_count() const { return static_cast<int>(impl_->instances.size()); }
const Mesh& EmbreeScene::mesh(int mesh_index) const {
  impl_->CheckMesh(mesh_index);
  return impl_->meshes[mesh_index].mesh;
}
const std::vector<Eigen::Vector3d>& EmbreeScene::face_normals(int mesh_index) const {
  impl_->CheckMesh(mesh_index);
  return impl_->meshes[mesh_index].face_normals;
}
const std::vector<uint8_t>& EmbreeScene::smooth_faces(int mesh_index) const {
  impl_->CheckMesh(mesh_index);
  return impl_->meshes[mesh_index].smooth_faces;
}
int EmbreeScene::instance_mesh(int instance) const {
  impl_->CheckInstance(instance);
  return impl_->instances[instance].mesh_index;
}
int EmbreeScene::instance_obj_id(int instance) const {
  impl_->CheckInstance(instance);
  return impl_->instances[instance].obj_id;
}
bool EmbreeScene::instance_visible(int instance) const {
  impl_->CheckInstance(instance);
  return impl_->instances[instance].visible;
}
const Material& EmbreeScene::instance_material(int instance) const {
  impl_->CheckInstance(instance);
  return impl_->instances[instance].material;
}
const Rigid3d& EmbreeScene::instance_pose(int instance) const {
  impl_->CheckInstance(instance);
  return impl_->instances[instance].cam_from_obj;
}
RTCSceneTy* EmbreeScene::top_level_handle() const {
  if (impl_->top_dirty) throw std::logic_error("EmbreeScene: render before Commit");
  return impl_->top;
}
RTCSceneTy* EmbreeScene::mesh_handle(int mesh_index) const {
  impl_->CheckMesh(mesh_index);
  return impl_->meshes[mesh_index].scene;
}

}  // namespace rrbench
