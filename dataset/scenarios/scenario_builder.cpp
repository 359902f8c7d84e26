#include "dataset/scenarios/scenario_builder.h"

#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench {

int CatalogueObjectId(const std::string& asset_name) {
  static const std::vector<std::string> kCatalogue = {
      "foam_brick",  "cracker_box", "sugar_box",    "tomato_soup_can", "mustard_bottle", "tuna_fish_can",
      "gelatin_box", "potted_meat_can", "quad1",    "quad2",           "dingo_black",    "dingo_blue",
      "dingo_purple", "dingo_red",  "dingo_teal",   "dingo_yellow"};
  const auto it = std::find(kCatalogue.begin(), kCatalogue.end(), asset_name);
  if (it != kCatalogue.end()) return static_cast<int>(it - kCatalogue.begin()) + 1;
  uint64_t hash = 0xCBF29CE484222325ULL;  // FNV-1a: the same id for the same name on every run
  for (unsigned char c : asset_name) hash = (hash ^ c) * 0x100000001B3ULL;
  return 101 + static_cast<int>(hash % 899);
}

Rigid3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d rotation;
  rotation << right, down, forward;
  return Rigid3d(rotation, eye);
}

int AddSceneObject(SceneDescription& description, const Asset& asset, int obj_id, std::vector<Rigid3d> world_from_obj) {
  int mesh_index = -1;
  for (size_t i = 0; i < description.mesh_names.size(); ++i) {
    if (description.mesh_names[i] == asset.name) mesh_index = static_cast<int>(i);
  }
  if (mesh_index < 0) {
    mesh_index = static_cast<int>(description.meshes.size());
    description.meshes.push_back(asset.mesh);
    description.mesh_names.push_back(asset.name);
  }
  SceneObject object;
  object.mesh = mesh_index;
  object.obj_id = obj_id;
  object.material = asset.material;
  object.world_from_obj = std::move(world_from_obj);
  description.objects.push_back(std::move(object));
  return static_cast<int>(description.objects.size()) - 1;
}

VideoBuild BuildVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets) {
  VideoBuild build;
  SceneDescription& description = build.description;
  description.intrinsics = script.camera.ToIntrinsics();
  description.frame_rate_hz = script.frame_rate_hz;
  description.sensor = script.sensor;
  description.seed = DeriveSeed(seed, 1);
  // A sun from a seeded direction above the horizon, and a sky-coloured ambient term.
  Rng rng(DeriveSeed(seed, 2));
  const double azimuth = rng.Uniform(0.0, 2.0 * M_PI), elevation = rng.Uniform(35.0, 70.0) * M_PI / 180.0;
  DirectionalLight sun;
  sun.direction_in_cam = -Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  sun.color = Eigen::Vector3d::Constant(rng.Uniform(0.7, 0.9));
  description.lighting_in_world.lights = {sun};
  description.lighting_in_world.ambient = Eigen::Vector3d::Constant(rng.Uniform(0.25, 0.35));
  description.lighting_in_world.background = Eigen::Vector3d(0.55, 0.6, 0.68);
  const uint64_t family_seed = DeriveSeed(seed, 3);
  if (script.family == "franka") {
    BuildFrankaVideo(script, spec, family_seed, assets, build);
  } else if (script.family == "drone") {
    BuildDroneVideo(script, spec, family_seed, assets, build);
  } else {
    BuildDingoVideo(script, spec, family_seed, assets, build);
  }
  for (const SceneObject& object : description.objects) {
    if (object.obj_id > 0) build.tracked_names.push_back(description.mesh_names[object.mesh]);
  }
  return build;
}

}  // namespace rrbench
