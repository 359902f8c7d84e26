#include "dataset/scenarios/scenario_builder.h"

#include <catch2/catch.hpp>

#include "dataset/scenarios/ground_routes.h"
#include "dataset/scenarios/panda_kinematics.h"
#include "support/temporary_directory.h"

#include <fstream>

namespace rrbench {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(RRBENCH_TEST_DATA_DIR) / ".." / ".." / "scenes";

const SceneObject& Tracked(const SceneDescription& description, int index = 0) {
  int seen = 0;
  for (const SceneObject& object : description.objects) {
    if (object.obj_id > 0 && seen++ == index) return object;
  }
  FAIL("no tracked object " << index);
  return description.objects.front();
}

TEST_CASE("Drones in generated videos respect the speed and acceleration limits", "[scenario_builder]") {
  ScenarioScript script = ReadScenarioScript(kScenes / "drone" / "gates.json");
  AssetLibrary assets;
  for (const char* layout : {"linear", "orbital", "figure_eight"}) {
    for (uint64_t seed : {1, 2}) {
      VideoSpec spec;
      spec.layout = layout;
      spec.frames = 400;
      const VideoBuild build = BuildVideo(script, spec, seed, assets);
      const std::vector<Rigid3d>& poses = Tracked(build.description).world_from_obj;
      REQUIRE(poses.size() == 400);
      const double dt = 1.0 / script.frame_rate_hz;
      double fastest = 0.0, hardest = 0.0;
      for (size_t f = 1; f + 1 < poses.size(); ++f) {
        const Eigen::Vector3d previous = poses[f - 1].translation, current = poses[f].translation, next = poses[f + 1].translation;
        fastest = std::max(fastest, (next - current).norm() / dt);
        hardest = std::max(hardest, (next - 2.0 * current + previous).norm() / (dt * dt));
      }
      INFO(layout << " seed " << seed);
      CHECK(fastest <= script.drone.limits.max_speed);
      CHECK(hardest <= script.drone.limits.max_acceleration);
      CHECK(fastest > 0.5 * script.drone.limits.max_speed);  // agile, not idle
      CHECK(build.tracked_names.size() == 1);
    }
  }
}

TEST_CASE("Dingo robots never meet each other or an obstacle", "[scenario_builder]") {
  const ScenarioScript script = ReadScenarioScript(kScenes / "dingo" / "factory.json");
  AssetLibrary assets;
  const RoutePlannerOptions planner;
  for (uint64_t seed : {3, 4, 5}) {
    const VideoBuild build = BuildVideo(script, VideoSpec(), seed, assets);
    const SceneDescription& description = build.description;
    std::vector<FloorObstacle> obstacles;
    std::vector<const SceneObject*> robots;
    for (const SceneObject& object : description.objects) {
      const std::string& name = description.mesh_names[object.mesh];
      if (object.obj_id > 0) robots.push_back(&object);
      if (name.rfind("obstacle_box", 0) != 0) continue;
      const Eigen::AlignedBox3d box = BoundingBox(description.meshes[object.mesh].vertices);
      FloorObstacle obstacle;
      obstacle.centre = object.world_from_obj[0].translation.head<2>();
      obstacle.half_extent = 0.5 * box.sizes().head<2>();
      const Eigen::Matrix3d& rotation = object.world_from_obj[0].rotation;
      obstacle.yaw = std::atan2(rotation(1, 0), rotation(0, 0));
      obstacles.push_back(obstacle);
    }
    REQUIRE(robots.size() == 3);
    REQUIRE(obstacles.size() >= 5);
    REQUIRE(obstacles.size() <= 7);
    for (int f = 0; f < description.frame_count(); ++f) {
      for (size_t a = 0; a < robots.size(); ++a) {
        const Eigen::Vector2d position = robots[a]->world_from_obj[f].translation.head<2>();
        for (const FloorObstacle& obstacle : obstacles) REQUIRE(obstacle.Distance(position) >= planner.robot_radius);
        for (size_t b = a + 1; b < robots.size(); ++b) {
          REQUIRE((position - robots[b]->world_from_obj[f].translation.head<2>()).norm() >= 2.0 * planner.robot_radius);
        }
      }
    }
  }
}

TEST_CASE("The Panda stays inside its joint limits and its gripper reaches every grasp point", "[scenario_builder]") {
  const ScenarioScript script = ReadScenarioScript(kScenes / "franka" / "pick_place.json");
  AssetLibrary assets;
  int picks_checked = 0;
  for (uint64_t seed : {6, 7, 8, 9}) {
    const VideoBuild build = BuildVideo(script, VideoSpec(), seed, assets);
    REQUIRE(build.arm_joints.size() == static_cast<size_t>(build.description.frame_count()));
    for (const auto& joints : build.arm_joints) REQUIRE(PandaKinematics::WithinLimits(joints));
    CHECK(build.max_grasp_error < 0.005);
    // The picked object moves with the gripper: some tracked object leaves its first pose.
    bool moved = false;
    for (const SceneObject& object : build.description.objects) {
      if (object.obj_id <= 0) continue;
      for (const Rigid3d& pose : object.world_from_obj) {
        if ((pose.translation - object.world_from_obj.front().translation).norm() > 0.05) moved = true;
      }
    }
    CHECK(moved);
    picks_checked += moved ? 1 : 0;
    CHECK(build.tracked_names.size() >= 2);
    CHECK(build.tracked_names.size() <= 4);
  }
  CHECK(picks_checked == 4);
}

// The scene object whose mesh is called `name`.
const SceneObject& ObjectOfMesh(const SceneDescription& description, const std::string& name) {
  for (const SceneObject& object : description.objects) {
    if (description.mesh_names.at(object.mesh) == name) return object;
  }
  FAIL("no object of mesh " << name);
  return description.objects.front();
}

TEST_CASE("A mesh replacing a Panda link is placed in that link's frame and changes nothing else", "[scenario_builder][panda]") {
  const ScenarioScript script = ReadScenarioScript(kScenes / "franka" / "pick_place.json");
  VideoSpec spec;
  spec.frames = 60;
  AssetLibrary procedural;
  const VideoBuild before = BuildVideo(script, spec, 6, procedural);
  // A link 4 that no procedural part resembles: a box off its joint axis, [0.02, 0.07] x
  // [0.01, 0.05] x [-0.05, 0.25] in the link frame (the description's panda_link4).
  testing::TemporaryDirectory folder;
  {
    std::ofstream obj(folder / "panda_link4.obj");
    for (double x : {0.02, 0.07}) {
      for (double y : {0.01, 0.05}) {
        for (double z : {-0.05, 0.25}) obj << "v " << x << " " << y << " " << z << "\n";
      }
    }
    obj << "f 1 2 4\nf 1 4 3\nf 5 7 8\nf 5 8 6\nf 1 5 6\nf 1 6 2\nf 3 4 8\nf 3 8 7\nf 1 3 7\nf 1 7 5\n"
           "f 2 6 8\nf 2 8 4\n";
  }
  AssetLibrary replaced(folder.path());
  const VideoBuild after = BuildVideo(script, spec, 6, replaced);
  CHECK_NOTHROW(replaced.CheckNothingIgnored());
  CHECK(replaced.Records().at("panda_link4").at("source") == "files");
  CHECK(replaced.Records().at("panda_link3").at("source") == "procedural");

  // Everything but link 4's mesh is the same: meshes, objects, poses, camera.
  const SceneDescription &a = before.description, &b = after.description;
  REQUIRE(a.meshes.size() == b.meshes.size());
  REQUIRE(a.mesh_names == b.mesh_names);
  for (size_t m = 0; m < a.meshes.size(); ++m) {
    INFO(a.mesh_names[m]);
    CHECK((a.meshes[m].vertices == b.meshes[m].vertices) == (a.mesh_names[m] != "panda_link4"));
  }
  REQUIRE(a.objects.size() == b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    REQUIRE(a.objects[i].mesh == b.objects[i].mesh);
    REQUIRE(a.objects[i].world_from_obj.size() == b.objects[i].world_from_obj.size());
    for (size_t f = 0; f < a.objects[i].world_from_obj.size(); ++f) {
      REQUIRE(a.objects[i].world_from_obj[f].ToMatrix() == b.objects[i].world_from_obj[f].ToMatrix());
    }
  }
  REQUIRE(before.arm_joints == after.arm_joints);

  // Link 4's box in the world follows the link frame of the kinematics, frame by frame: its
  // corners are where LinkFrames(q)[3] (the description's panda_link4) puts the file's corners.
  const SceneObject& link4 = ObjectOfMesh(b, "panda_link4");
  const Mesh& mesh = b.meshes.at(link4.mesh);
  REQUIRE(mesh.vertices.size() == 8);
  const Rigid3d world_from_base(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, script.franka.table_height));
  double largest_motion = 0.0;
  for (size_t f = 0; f < after.arm_joints.size(); ++f) {
    const Rigid3d world_from_link = world_from_base * PandaKinematics::LinkFrames(after.arm_joints[f])[3];
    for (const Eigen::Vector3d& vertex : mesh.vertices) {
      CHECK((link4.world_from_obj[f] * vertex - world_from_link * vertex).norm() < 1e-9);
    }
    largest_motion = std::max(largest_motion, (world_from_link.translation - link4.world_from_obj[0].translation).norm());
  }
  CHECK(largest_motion > 0.05);  // the arm moved during the video, and the box with it
}

TEST_CASE("Building a video is deterministic in its seed", "[scenario_builder]") {
  const ScenarioScript script = ReadScenarioScript(kScenes / "drone" / "gates.json");
  AssetLibrary assets;
  VideoSpec spec;
  spec.frames = 50;
  const VideoBuild a = BuildVideo(script, spec, 42, assets), b = BuildVideo(script, spec, 42, assets),
                   c = BuildVideo(script, spec, 43, assets);
  REQUIRE(a.description.world_from_cam.size() == b.description.world_from_cam.size());
  for (size_t f = 0; f < a.description.world_from_cam.size(); ++f) {
    REQUIRE(a.description.world_from_cam[f].ToMatrix() == b.description.world_from_cam[f].ToMatrix());
  }
  CHECK(a.description.world_from_cam[10].ToMatrix() != c.description.world_from_cam[10].ToMatrix());
}

TEST_CASE("LookAt gives OpenCV camera axes", "[scenario_builder]") {
  const Rigid3d world_from_cam = LookAt(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(5, 0, 1));
  CHECK(world_from_cam.rotation.col(2).isApprox(Eigen::Vector3d(1, 0, 0)));   // z forward
  CHECK(world_from_cam.rotation.col(1).isApprox(Eigen::Vector3d(0, 0, -1)));  // y down
  CHECK(world_from_cam.rotation.col(0).isApprox(Eigen::Vector3d(0, -1, 0)));  // x right
  CHECK(IsRotation(world_from_cam.rotation, 1e-12));
}

}  // namespace
}  // namespace rrbench
