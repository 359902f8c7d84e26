// Agile drone: a quadcopter flies laps of a ring-gate course (linear, orbital or figure-eight) on
// a minimum-snap trajectory under speed, acceleration and body-rate limits, its attitude from
// differential flatness; a hand-held camera follows it with lag and shake, so it leaves the view
// and comes back, and gates and pillars hide it (docs/scenarios.md).
#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/scenarios/min_snap_trajectory.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/scenarios/quadrotor_attitude.h"
#include "dataset/core/random.h"
#include "dataset/scenarios/scenario_builder.h"

namespace rrbench {
namespace {

constexpr double kGateCentreHeight = 1.5;  // ring_gate's ring centre above its post's foot

struct Course {
  std::vector<Eigen::Vector3d> waypoints;  // closed loop
  std::vector<int> gate_waypoints;         // which waypoints carry a gate
  Eigen::Vector3d operator_position;
};

Course MakeCourse(const std::string& layout, const DroneScript& drone, Rng& rng) {
  Course course;
  const double size = rng.Uniform(drone.course_radius.low, drone.course_radius.high);
  const int gates = static_cast<int>(rng.UniformInt(drone.gates[0], drone.gates[1]));
  auto height = [&] { return rng.Uniform(drone.flight_height.low, drone.flight_height.high); };
  const int points = std::max(2 * gates, 8);
  if (layout == "orbital") {
    for (int i = 0; i < points; ++i) {
      const double angle = 2.0 * M_PI * i / points;
      const double radius = size * (i % 2 == 0 ? 1.0 : rng.Uniform(0.8, 1.2));
      course.waypoints.emplace_back(radius * std::cos(angle), radius * std::sin(angle), height());
    }
    const double offset = rng.Uniform(0.0, 0.3 * size), direction = rng.Uniform(0.0, 2.0 * M_PI);
    course.operator_position = Eigen::Vector3d(offset * std::cos(direction), offset * std::sin(direction), drone.camera_height);
  } else if (layout == "figure_eight") {
    for (int i = 0; i < points; ++i) {
      const double angle = 2.0 * M_PI * i / points;
      course.waypoints.emplace_back(size * std::sin(angle), size * std::sin(angle) * std::cos(angle),
                                    height() + (i % 2 ? 0.3 : 0.0));
    }
    course.operator_position = Eigen::Vector3d(rng.Uniform(-0.3, 0.3) * size, -(0.5 * size + rng.Uniform(2.0, 4.0)),
                                               drone.camera_height);
  } else {  // linear: a racetrack, out along one straight and back along the other
    const double half_width = rng.Uniform(1.5, 3.0);
    const int per_side = std::max(2, points / 2 - 1);
    for (int i = 0; i < per_side; ++i) {
      course.waypoints.emplace_back(-size + 2.0 * size * i / (per_side - 1), -half_width, height());
    }
    course.waypoints.emplace_back(size + half_width, 0.0, height());
    for (int i = 0; i < per_side; ++i) {
      course.waypoints.emplace_back(size - 2.0 * size * i / (per_side - 1), half_width, height());
    }
    course.waypoints.emplace_back(-size - half_width, 0.0, height());
    course.operator_position = Eigen::Vector3d(rng.Uniform(-0.3, 0.3) * size, -(half_width + rng.Uniform(2.5, 4.5)),
                                               drone.camera_height);
  }
  // Gates on evenly spaced waypoints.
  const int count = static_cast<int>(course.waypoints.size());
  for (int g = 0; g < gates && g < count; ++g) course.gate_waypoints.push_back(g * count / std::min(gates, count));
  return course;
}

// Smooth hand-held shake: a sum of three sines per axis, scaled to `stddev` radians.
struct Shake {
  std::array<std::array<double, 3>, 3> frequency{}, phase{};
  double amplitude = 0.0;
  Eigen::Vector3d At(double t) const {
    Eigen::Vector3d angles;
    for (int axis = 0; axis < 3; ++axis) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) sum += std::sin(2.0 * M_PI * frequency[axis][k] * t + phase[axis][k]);
      angles[axis] = amplitude * sum;
    }
    return angles;
  }
};

}  // namespace

void BuildDroneVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets,
                     VideoBuild& build) {
  const DroneScript& drone = script.drone;
  const std::string file = script.source.string();
  SceneDescription& description = build.description;
  Rng rng(seed);
  const int frames = spec.frames > 0 ? spec.frames : static_cast<int>(rng.UniformInt(drone.frames[0], drone.frames[1]));
  std::string drone_name = spec.objects.empty() ? drone.drones[rng.UniformInt(0, drone.drones.size() - 1)] : spec.objects[0];
  if (spec.objects.size() > 1) throw InputError(file, "videos[].objects", "expected one drone per video");
  std::string layout = spec.layout.empty() ? drone.layouts[rng.UniformInt(0, drone.layouts.size() - 1)] : spec.layout;
  if (layout != "linear" && layout != "orbital" && layout != "figure_eight") {
    throw InputError(file, "videos[].layout", "expected linear, orbital or figure_eight (got \"" + layout + "\")");
  }
  const Course course = MakeCourse(layout, drone, rng);
  // The roll-pitch rate and the yaw rate share the body-rate bound: |omega|^2 = tilt rate^2 + yaw rate^2.
  const double body_rate = drone.max_body_rate_deg_s * M_PI / 180.0, yaw_rate = drone.max_yaw_rate_deg_s * M_PI / 180.0;
  const FlightLimits limits{drone.limits, std::sqrt(body_rate * body_rate - yaw_rate * yaw_rate)};
  const MinSnapTrajectory path(course.waypoints, limits);
  const double dt = 1.0 / script.frame_rate_hz;
  const double start_time = rng.Uniform(0.0, path.Duration());

  // The drone's poses: thrust along a + g, the nose following the velocity at a bounded yaw rate,
  // settled for two seconds before the first frame.
  std::vector<Rigid3d> world_from_drone(frames);
  HeadingFollower::Options heading_options;
  heading_options.max_yaw_rate = yaw_rate;
  constexpr int kHeadingSteps = 8;  // integration steps per frame
  constexpr double kSettle = 2.0;
  const Eigen::Vector3d settle_velocity = path.Velocity(start_time - kSettle);
  HeadingFollower heading(std::atan2(settle_velocity.y(), settle_velocity.x()), heading_options);
  const int settle_steps = static_cast<int>(std::round(kSettle / dt)) * kHeadingSteps;
  const double step = dt / kHeadingSteps;
  for (int k = 1; k <= settle_steps; ++k) heading.Step(path.Velocity(start_time - kSettle + k * step), step);
  for (int f = 0; f < frames; ++f) {
    const double t = start_time + f * dt;
    if (f > 0) {
      for (int k = 1; k <= kHeadingSteps; ++k) heading.Step(path.Velocity(t - dt + k * step), step);
    }
    world_from_drone[f] = Rigid3d(FlatAttitude(path.Acceleration(t), heading.heading()), path.Position(t));
  }

  // Ground, gates facing along the path, pillars between the operator and the course.
  Mesh ground = MakePlane(60.0, 60.0, 6);
  Asset floor{"drone_ground", ground, Material()};
  floor.material.procedural.kind = ProceduralTexture::Kind::kChecker;
  floor.material.procedural.period = 2.0;
  floor.material.procedural.color_a = Eigen::Vector3d(0.36, 0.42, 0.30);
  floor.material.procedural.color_b = Eigen::Vector3d(0.30, 0.36, 0.26);
  floor.material.specular = 0.0;
  AddSceneObject(description, floor, 0, {Rigid3d()});
  const Asset& gate = assets.Get("ring_gate", file);
  std::vector<Eigen::Vector3d> path_samples;
  for (double t = 0.0; t < path.Duration(); t += 0.05) path_samples.push_back(path.Position(t));
  for (int index : course.gate_waypoints) {
    const Eigen::Vector3d centre = course.waypoints[index];
    // Path direction at the gate: from the nearest sample's neighbours.
    size_t nearest = 0;
    for (size_t k = 0; k < path_samples.size(); ++k) {
      if ((path_samples[k] - centre).squaredNorm() < (path_samples[nearest] - centre).squaredNorm()) nearest = k;
    }
    const Eigen::Vector3d along =
        path_samples[(nearest + 1) % path_samples.size()] - path_samples[(nearest + path_samples.size() - 1) % path_samples.size()];
    const double yaw = std::atan2(along.y(), along.x()) - M_PI / 2;  // the gate opening faces +y
    AddSceneObject(description, gate, 0,
                   {Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), yaw),
                            Eigen::Vector3d(centre.x(), centre.y(), centre.z() - kGateCentreHeight))});
  }
  for (int pillar = 0; pillar < drone.pillars; ++pillar) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Eigen::Vector3d target = path_samples[rng.UniformInt(0, path_samples.size() - 1)];
      const double share = rng.Uniform(0.6, 0.9);
      Eigen::Vector3d position = course.operator_position + share * (target - course.operator_position);
      position.z() = 0.0;
      double clearance = 1e9;
      for (const Eigen::Vector3d& sample : path_samples) {
        clearance = std::min(clearance, (sample.head<2>() - position.head<2>()).norm());
      }
      if (clearance < 0.8 || (position.head<2>() - course.operator_position.head<2>()).norm() < 2.5) continue;
      const Eigen::Vector3d size(rng.Uniform(0.3, 0.5), rng.Uniform(0.3, 0.5), rng.Uniform(3.0, 4.0));
      Asset box = MakeObstacleBox(size, rng.Next());
      box.name = "pillar_" + std::to_string(pillar);  // each pillar its own mesh
      AddSceneObject(description, box, 0,
                     {Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), rng.Uniform(0, M_PI)), position)});
      break;
    }
  }
  AddSceneObject(description, assets.Get(drone_name, file + ": drone.drones"), CatalogueObjectId(drone_name),
                 world_from_drone);

  // The operator aims at where the drone was `lag` seconds ago, with hand-held shake.
  const double lag = rng.Uniform(drone.camera_lag_s.low, drone.camera_lag_s.high);
  Shake shake;
  shake.amplitude = drone.shake_deg * M_PI / 180.0 / std::sqrt(1.5);  // three unit sines: variance 1.5
  for (auto& axis : shake.frequency) for (double& f : axis) f = rng.Uniform(0.3, 3.0);
  for (auto& axis : shake.phase) for (double& p : axis) p = rng.Uniform(0.0, 2.0 * M_PI);
  description.world_from_cam.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = start_time + f * dt;
    const Eigen::Vector3d aim = path.Position(t - lag);
    const Eigen::Vector3d eye = course.operator_position + Eigen::Vector3d(0, 0, 0.03 * std::sin(1.7 * f * dt));
    const Rigid3d look = LookAt(eye, aim);
    const Eigen::Vector3d angles = shake.At(f * dt);
    const Eigen::Matrix3d jitter = AxisAngleRotation(Eigen::Vector3d::UnitX(), angles.x()) *
                                   AxisAngleRotation(Eigen::Vector3d::UnitY(), angles.y()) *
                                   AxisAngleRotation(Eigen::Vector3d::UnitZ(), angles.z());
    description.world_from_cam[f] = Rigid3d(look.rotation * jitter, eye);
  }
}

}  // namespace rrbench
