#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "dataset/core/intrinsics.h"
#include "dataset/core/mesh_io.h"
#include "dataset/scenarios/asset_spec.h"
#include "dataset/render/sensor_model.h"
#include "dataset/scenarios/timed_path.h"
#include "dataset/annotation/visibility_events.h"

namespace rrbench {

/// A closed range [low, high] from which a value is drawn uniformly.
struct Range {
  double low = 0.0;
  double high = 0.0;
};

/// The camera a family renders with.
struct CameraScript {
  int width = 640;
  int height = 480;
  double vertical_fov_deg = 50.0;
  /// Pinhole intrinsics with square pixels and the principal point at the image centre.
  Intrinsics ToIntrinsics() const;
};

/// Franka-YCB pick and place (docs/scenarios.md, "franka").
struct FrankaScript {
  int frames = 450;
  /// Candidate objects; a video names its own in the preset or draws `objects_per_video`.
  std::vector<std::string> objects = {"foam_brick", "cracker_box", "sugar_box", "tomato_soup_can",
                                      "mustard_bottle", "tuna_fish_can", "gelatin_box", "potted_meat_can"};
  std::array<int, 2> objects_per_video = {2, 4};
  Range camera_height = {0.85, 1.50};    ///< metres above the floor (the table top is at 0.75 m)
  Range camera_arc_deg = {45.0, 180.0};  ///< arc the camera orbits through over the video
  Range camera_radius = {0.9, 1.3};      ///< horizontal distance from the table centre, metres
  double table_height = 0.75;
  double seconds_per_pick = 7.5;         ///< one pick-and-place cycle
};

/// Agile drone through ring gates (docs/scenarios.md, "drone").
struct DroneScript {
  std::array<int, 2> frames = {800, 1000};
  std::vector<std::string> drones = {"quad1", "quad2"};
  std::vector<std::string> layouts = {"linear", "orbital", "figure_eight"};
  std::array<int, 2> gates = {5, 8};
  MotionLimits limits = {7.0, 15.0};
  double max_body_rate_deg_s = 400.0;   ///< bound on the body's angular speed, deg/s
  double max_yaw_rate_deg_s = 200.0;    ///< bound on the heading's rate, deg/s (< max_body_rate_deg_s)
  Range course_radius = {2.0, 4.0};      ///< orbital radius, half length of the figure eight or line
  Range flight_height = {1.0, 2.5};
  int pillars = 3;                       ///< occluding pillars near the course
  Range camera_lag_s = {0.25, 0.6};      ///< the operator's pan lags the drone by this much
  double shake_deg = 1.5;                ///< hand-held shake, standard deviation
  double camera_height = 1.6;
};

/// Dingo robots in a factory (docs/scenarios.md, "dingo").
struct DingoScript {
  int frames = 450;                       ///< 15 s at 30 Hz
  int robots = 3;
  std::vector<std::string> colors = {"black", "blue", "purple", "red", "teal", "yellow"};
  double scene_radius = 6.0;
  std::array<int, 2> obstacles = {5, 7};
  double max_obstacle_height = 2.0;
  double robot_speed = 1.0;
  Range camera_height = {3.0, 4.5};        ///< the camera's mast
  Range camera_orbit_deg = {0.0, 60.0};    ///< the mast's platform moves through this arc
};


/// A scenario script: one family's generator settings (scenes/<family>/*.json).
struct ScenarioScript {
  std::string family;  ///< "franka", "drone" or "dingo"
  double frame_rate_hz = 30.0;
  CameraScript camera;
  SensorModel sensor;
  EventAnnotationOptions annotation;
  FrankaScript franka;
  DroneScript drone;
  DingoScript dingo;
  /// "assets": {"NAME": spec} (ParseAssetSpec, paths relative to the script's folder)
  std::map<std::string, AssetSpec> asset_files;
  std::filesystem::path source;  ///< the file it was read from
};

/// What one video of a preset asks for beyond its script (all optional).
struct VideoSpec {
  std::vector<std::string> objects;  ///< franka objects, dingo colours or the drone
  std::string layout;                ///< drone course layout
  int frames = 0;                    ///< 0 = the script's
  /// 0: the video draws from the seed derived from the benchmark seed and its scene id; k > 0:
  /// from the k-th alternative of that seed (another draw of the same video, still changing
  /// with the benchmark seed), to pick a draw whose events a short preset needs.
  int variant = 0;
};

/// One family of a preset: its script and its videos.
struct PresetFamily {
  ScenarioScript script;
  std::vector<VideoSpec> videos;
};

/// A benchmark preset (scenes/mini.json, scenes/dev.json, scenes/full.json).
struct Preset {
  std::string name;
  uint64_t seed = 0;
  std::vector<PresetFamily> families;
  std::filesystem::path source;
};

/// Reads a scenario script; unknown keys are rejected and every error names the file and the
/// key path. Throws InputError.
ScenarioScript ReadScenarioScript(const std::filesystem::path& path);

/// Reads a preset and the scripts it names (paths relative to the preset's folder); at most
/// 999999 videos in all (scene ids have six digits). Throws InputError naming the file and key path.
Preset ReadPreset(const std::filesystem::path& path);

/// The preset file for `name_or_path`: "mini", "dev" and "full" resolve to the installed scenes/
/// folder, anything else is a path.
std::filesystem::path ResolvePresetPath(const std::string& name_or_path);

}  // namespace rrbench
