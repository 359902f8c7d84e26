#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dataset/engine/generator.h"
#include "dataset/scenarios/scenario_assets.h"
#include "dataset/scenarios/scenario_script.h"

namespace rrbench {

/// One video of a scenario, ready for GenerateScene.
struct VideoBuild {
  SceneDescription description;
  /// Asset name of each ground-truth object, in gt-index order (the order of the description's
  /// objects with obj_id > 0).
  std::vector<std::string> tracked_names;
  /// Checks the scenario made while building, for tests and the notes in benchmark.json: for
  /// Franka, the largest distance between the gripper and a grasp point (metres).
  double max_grasp_error = 0.0;
  /// Franka only: the arm's joint angles per frame.
  std::vector<Eigen::Matrix<double, 7, 1>> arm_joints;
};

/// The benchmark-wide obj_id of a tracked asset: the eight YCB objects 1-8, quad1 9, quad2 10,
/// dingo_black..dingo_yellow 11-16 (the order of docs/scenarios.md); any other name 101-999 from
/// a hash of the name (GenerateBenchmark refuses two names with one id).
int CatalogueObjectId(const std::string& asset_name);

/// Builds video `spec` of `script` from `seed`: assets, layout, motion of every object and of the
/// camera, lighting and sensor. Deterministic: the same inputs give the same description.
/// Throws InputError (naming the script and key) for an unknown asset or a spec the script
/// cannot satisfy (too many objects, an unknown layout).
VideoBuild BuildVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets);

/// world_from_cam of a camera at `eye` looking at `target` with world +z up (OpenCV axes: x right,
/// y down, z forward). Precondition: target - eye is not parallel to +z.
Rigid3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// Adds `asset` to the description (its mesh once per asset name: assets of different shape need
/// different names) and an object of it; returns the object's index in description.objects.
int AddSceneObject(SceneDescription& description, const Asset& asset, int obj_id,
                   std::vector<Rigid3d> world_from_obj);

// Family builders (one file each), called by BuildVideo with the description's camera, sensor
// and lighting already set.
void BuildFrankaVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets,
                      VideoBuild& build);
void BuildDroneVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets,
                     VideoBuild& build);
void BuildDingoVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets,
                     VideoBuild& build);

}  // namespace rrbench
