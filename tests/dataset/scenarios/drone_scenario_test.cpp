// The drone family's flight: body rates, tilt and heading of generated drone videos, and the same
// checks failing on the attitude model the family had before minimum-snap trajectories.
#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/scenarios/min_snap_trajectory.h"
#include "dataset/scenarios/quadrotor_attitude.h"
#include "dataset/scenarios/scenario_builder.h"
#include "dataset/scenarios/timed_path.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(RRBENCH_TEST_DATA_DIR) / ".." / ".." / "scenes";
constexpr double kDegree = M_PI / 180.0;

double RotationAngle(const Eigen::Matrix3d& rotation) {
  return std::acos(std::clamp(0.5 * (rotation.trace() - 1.0), -1.0, 1.0));
}

// What a flight does between consecutive frames, from world_from_body poses at `dt` seconds.
struct FlightReport {
  double max_body_rate = 0.0;    // rad/s: angle of R(f)^T R(f + 1) / dt
  double max_tilt = 0.0;         // rad: body z from the world's vertical
  double max_heading_step = 0.0; // rad: change of the nose's horizontal direction in one frame
};

FlightReport Fly(const std::vector<Rigid3d>& world_from_body, double dt) {
  FlightReport report;
  for (size_t f = 0; f < world_from_body.size(); ++f) {
    const Eigen::Matrix3d& rotation = world_from_body[f].rotation;
    report.max_tilt = std::max(report.max_tilt, std::acos(std::clamp(rotation(2, 2), -1.0, 1.0)));
    if (f == 0) continue;
    const Eigen::Matrix3d& previous = world_from_body[f - 1].rotation;
    report.max_body_rate = std::max(report.max_body_rate, RotationAngle(previous.transpose() * rotation) / dt);
    const double heading = std::atan2(rotation(1, 0), rotation(0, 0));
    const double previous_heading = std::atan2(previous(1, 0), previous(0, 0));
    report.max_heading_step =
        std::max(report.max_heading_step, std::abs(std::remainder(heading - previous_heading, 2.0 * M_PI)));
  }
  return report;
}

// The test's acceptance rule: body rate within the script's bound, tilt within the level-flight
// bound of the acceleration limit, and the nose never turning by more than the body-rate bound
// allows in one frame (a heading flip turns it by about 180 degrees).
bool Plausible(const FlightReport& report, const DroneScript& drone, double dt) {
  const double body_rate = drone.max_body_rate_deg_s * kDegree;
  return report.max_body_rate <= body_rate && report.max_tilt <= LevelFlightTiltBound(drone.limits.max_acceleration) &&
         report.max_heading_step <= body_rate * dt;
}

// The drone family's attitude model before minimum-snap trajectories, kept here as the case the
// checks must catch: a C2 spline timed under the friction circle, the attitude set each frame
// from finite differences (thrust along a + g) and the velocity's heading, held below 0.3 m/s.
std::vector<Rigid3d> OldModelFlight(const std::vector<Eigen::Vector3d>& waypoints, const MotionLimits& limits,
                                    double start_time, int frames, double dt) {
  const TimedPath path(waypoints, true, limits);
  std::vector<Rigid3d> poses;
  double heading = 0.0;
  for (int f = 0; f < frames; ++f) {
    const double t = start_time + f * dt;
    const Eigen::Vector3d velocity = path.Velocity(t, 0.02), acceleration = path.Acceleration(t, 0.05);
    const Eigen::Vector3d z = (acceleration + Eigen::Vector3d(0, 0, kGravity)).normalized();
    heading = velocity.head<2>().norm() > 0.3 ? std::atan2(velocity.y(), velocity.x()) : heading;
    const Eigen::Vector3d y = z.cross(Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0)).normalized();
    Eigen::Matrix3d rotation;
    rotation << y.cross(z), y, z;
    poses.push_back(Rigid3d(rotation, path.Position(t)));
  }
  return poses;
}

const SceneObject& Drone(const SceneDescription& description) {
  for (const SceneObject& object : description.objects) {
    if (object.obj_id > 0) return object;
  }
  FAIL("no drone");
  return description.objects.front();
}

TEST_CASE("Generated drone videos of every layout fly within body-rate, tilt and heading bounds", "[drone_scenario]") {
  const ScenarioScript script = ReadScenarioScript(kScenes / "drone" / "gates.json");
  REQUIRE(script.drone.max_body_rate_deg_s == 400.0);
  const double dt = 1.0 / script.frame_rate_hz;
  AssetLibrary assets;
  for (const char* layout : {"linear", "orbital", "figure_eight"}) {
    for (uint64_t seed : {1, 2, 3, 4}) {
      VideoSpec spec;
      spec.layout = layout;
      spec.frames = 900;  // 30 s: several laps
      const VideoBuild build = BuildVideo(script, spec, seed, assets);
      const FlightReport report = Fly(Drone(build.description).world_from_obj, dt);
      INFO(layout << " seed " << seed << ": body rate " << report.max_body_rate / kDegree << " deg/s, tilt "
                  << report.max_tilt / kDegree << " deg, heading step " << report.max_heading_step / kDegree << " deg");
      CHECK(Plausible(report, script.drone, dt));
      CHECK(report.max_tilt > 20.0 * kDegree);  // it does bank into the turns
    }
  }
}

TEST_CASE("The flight checks fail on the old attitude model's jumps", "[drone_scenario]") {
  const ScenarioScript script = ReadScenarioScript(kScenes / "drone" / "gates.json");
  const double dt = 1.0 / script.frame_rate_hz;
  // An orbit of radius 3 m with alternating radii and heights, as the orbital layout draws it.
  std::vector<Eigen::Vector3d> waypoints;
  for (int i = 0; i < 12; ++i) {
    const double angle = 2.0 * M_PI * i / 12, radius = 3.0 * (i % 2 == 0 ? 1.0 : 0.85);
    waypoints.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 1.5 + (i % 3 == 0 ? 0.6 : 0.0));
  }
  const FlightReport old_model = Fly(OldModelFlight(waypoints, script.drone.limits, 0.0, 300, dt), dt);
  INFO("old model: body rate " << old_model.max_body_rate / kDegree << " deg/s, tilt " << old_model.max_tilt / kDegree);
  CHECK_FALSE(Plausible(old_model, script.drone, dt));
  CHECK(old_model.max_body_rate > 2.0 * script.drone.max_body_rate_deg_s * kDegree);

  // The new model on the same course passes the same checks.
  const double body_rate = script.drone.max_body_rate_deg_s * kDegree, yaw_rate = script.drone.max_yaw_rate_deg_s * kDegree;
  const MinSnapTrajectory path(waypoints, FlightLimits{script.drone.limits, std::sqrt(body_rate * body_rate - yaw_rate * yaw_rate)});
  HeadingFollower::Options options;
  options.max_yaw_rate = yaw_rate;
  const Eigen::Vector3d start_velocity = path.Velocity(0.0);
  HeadingFollower heading(std::atan2(start_velocity.y(), start_velocity.x()), options);
  std::vector<Rigid3d> poses;
  for (int f = 0; f < 300; ++f) {
    for (int k = 1; k <= 8 && f > 0; ++k) heading.Step(path.Velocity((f - 1) * dt + k * dt / 8), dt / 8);
    poses.push_back(Rigid3d(FlatAttitude(path.Acceleration(f * dt), heading.heading()), path.Position(f * dt)));
  }
  const FlightReport new_model = Fly(poses, dt);
  INFO("new model: body rate " << new_model.max_body_rate / kDegree << " deg/s, tilt " << new_model.max_tilt / kDegree);
  CHECK(Plausible(new_model, script.drone, dt));
}

TEST_CASE("A recorded heading flip and a one-frame tilt jump fail the checks", "[drone_scenario]") {
  DroneScript drone;
  const double dt = 1.0 / 30.0;
  // Level flight turning at 100 deg/s passes; the same with the nose flipped by 180 degrees at
  // one frame, or with the tilt jumping from 12 to 70 degrees (frame 108 of the old mini drone), fails.
  auto level = [](double heading, double tilt) {
    return Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), heading) * AxisAngleRotation(Eigen::Vector3d::UnitY(), tilt),
                   Eigen::Vector3d::Zero());
  };
  std::vector<Rigid3d> smooth, flipped, jumped;
  for (int f = 0; f < 60; ++f) {
    const double heading = 100.0 * kDegree * f * dt;
    smooth.push_back(level(heading, 12.0 * kDegree));
    flipped.push_back(level(heading + (f >= 30 ? M_PI : 0.0), 12.0 * kDegree));
    jumped.push_back(level(heading, (f >= 30 ? 70.0 : 12.0) * kDegree));
  }
  CHECK(Plausible(Fly(smooth, dt), drone, dt));
  CHECK_FALSE(Plausible(Fly(flipped, dt), drone, dt));
  CHECK_FALSE(Plausible(Fly(jumped, dt), drone, dt));
}

}  // namespace
}  // namespace rrbench
