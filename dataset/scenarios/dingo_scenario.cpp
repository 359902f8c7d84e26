// Dingo factory: three coloured Dingo robots drive collision-free waypoint routes among 5-7 box
// obstacles in a 6 m radius; a camera on a mast, carried slowly around the scene, watches them
// disappear behind obstacles (docs/scenarios.md).
#include <algorithm>
#include <cmath>

#include "dataset/scenarios/ground_routes.h"
#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "dataset/scenarios/scenario_builder.h"

namespace rrbench {

void BuildDingoVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets,
                     VideoBuild& build) {
  const DingoScript& dingo = script.dingo;
  const std::string file = script.source.string();
  SceneDescription& description = build.description;
  Rng rng(seed);
  const int frames = spec.frames > 0 ? spec.frames : dingo.frames;
  std::vector<std::string> colors = spec.objects;
  if (colors.empty()) {
    colors = dingo.colors;
    for (size_t i = colors.size(); i > 1; --i) std::swap(colors[i - 1], colors[rng.UniformInt(0, i - 1)]);
    colors.resize(dingo.robots);
  }
  for (std::string& color : colors) {
    if (color.rfind("dingo_", 0) != 0) color = "dingo_" + color;
  }

  // Obstacles, apart from each other so that robots can pass between them.
  FloorMap map;
  map.radius = dingo.scene_radius;
  const int obstacle_count = static_cast<int>(rng.UniformInt(dingo.obstacles[0], dingo.obstacles[1]));
  for (int attempt = 0; attempt < 2000 && static_cast<int>(map.obstacles.size()) < obstacle_count; ++attempt) {
    FloorObstacle obstacle;
    const double r = (map.radius - 2.0) * std::sqrt(rng.Uniform()), angle = rng.Uniform(0.0, 2.0 * M_PI);
    obstacle.centre = Eigen::Vector2d(r * std::cos(angle), r * std::sin(angle));
    obstacle.half_extent = Eigen::Vector2d(rng.Uniform(0.25, 0.75), rng.Uniform(0.25, 0.75));
    obstacle.yaw = rng.Uniform(0.0, M_PI);
    obstacle.height = rng.Uniform(0.6, dingo.max_obstacle_height);
    bool clear = true;
    for (const FloorObstacle& other : map.obstacles) {
      if ((other.centre - obstacle.centre).norm() < other.half_extent.norm() + obstacle.half_extent.norm() + 1.3) clear = false;
    }
    if (clear) map.obstacles.push_back(obstacle);
  }

  RoutePlannerOptions options;
  options.max_speed = dingo.robot_speed;
  const RoutePlanner planner(map, options);
  const std::vector<GroundTrajectory> routes =
      planner.Plan(static_cast<int>(colors.size()), frames, 1.0 / script.frame_rate_hz, rng.Next());

  AddSceneObject(description, assets.Get("factory_floor", file), 0, {Rigid3d()});
  for (const FloorObstacle& obstacle : map.obstacles) {
    const Eigen::Vector3d size(2.0 * obstacle.half_extent.x(), 2.0 * obstacle.half_extent.y(), obstacle.height);
    Asset box = MakeObstacleBox(size, rng.Next());
    box.name += "_" + std::to_string(&obstacle - &map.obstacles[0]);  // each box its own mesh
    AddSceneObject(description, box, 0,
                   {Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), obstacle.yaw),
                            Eigen::Vector3d(obstacle.centre.x(), obstacle.centre.y(), 0.0))});
  }
  for (size_t robot = 0; robot < colors.size(); ++robot) {
    std::vector<Rigid3d> poses(frames);
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector2d& position = routes[robot].positions[f];
      poses[f] = Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), routes[robot].headings[f]),
                         Eigen::Vector3d(position.x(), position.y(), 0.0));
    }
    AddSceneObject(description, assets.Get(colors[robot], file + ": dingo.colors"), CatalogueObjectId(colors[robot]), poses);
  }

  // The mast camera: just outside the scene, carried along an arc, looking down across the scene
  // centre and panning slowly from side to side.
  const double height = rng.Uniform(dingo.camera_height.low, dingo.camera_height.high);
  const double radius = map.radius + rng.Uniform(1.0, 2.0);
  const double start = rng.Uniform(0.0, 2.0 * M_PI);
  const double arc = rng.Uniform(dingo.camera_orbit_deg.low, dingo.camera_orbit_deg.high) * M_PI / 180.0 *
                     (rng.Uniform() < 0.5 ? -1.0 : 1.0);
  const double sweep = rng.Uniform(0.5, 1.5);  // metres the aim point swings sideways
  const double sweep_phase = rng.Uniform(0.0, 2.0 * M_PI);
  description.world_from_cam.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double s = static_cast<double>(f) / std::max(frames - 1, 1);
    const double angle = start + arc * s;
    const Eigen::Vector3d eye(radius * std::cos(angle), radius * std::sin(angle), height);
    const Eigen::Vector3d sideways(-std::sin(angle), std::cos(angle), 0.0);
    const Eigen::Vector3d target = sweep * std::sin(2.0 * M_PI * s + sweep_phase) * sideways;
    description.world_from_cam[f] = LookAt(eye, target);
  }
}

}  // namespace rrbench
