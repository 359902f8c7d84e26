// Franka-YCB: a table with 2-4 YCB objects; the Panda picks objects one after another, carries
// each to a free spot and places it, while the camera orbits the table (docs/scenarios.md).
#include <algorithm>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/scenarios/panda_kinematics.h"
#include "dataset/core/random.h"
#include "dataset/scenarios/scenario_builder.h"

namespace rrbench {
namespace {

constexpr double kFingerClearance = 0.015;  // opening beyond the object, per side

struct TableObject {
  std::string name;
  Eigen::AlignedBox3d box;  // object frame
  Eigen::Vector2d position;
  double yaw = 0.0;
  double radius = 0.0;      // bounding circle on the table
};

Rigid3d TablePose(const TableObject& object, double table_height) {
  return Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), object.yaw),
                 Eigen::Vector3d(object.position.x(), object.position.y(), table_height));
}

// Minimum-jerk time scaling on [0, 1].
double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

Rigid3d Interpolate(const Rigid3d& a, const Rigid3d& b, double s) {
  const Eigen::Quaterniond qa(a.rotation), qb(b.rotation);
  return Rigid3d(qa.slerp(s, qb).toRotationMatrix(), a.translation + s * (b.translation - a.translation));
}

// A top-down grasp of `object` at its pose: fingers close along the object's narrower
// horizontal axis, the fingertips `depth` below the top.
struct Grasp {
  Rigid3d base_from_tcp;  // in the robot base frame
  double width = 0.0;     // object width between the fingers
};

bool MakeGrasp(const TableObject& object, const Rigid3d& base_from_table_object, Grasp& grasp) {
  const Eigen::Vector3d size = object.box.sizes();
  const bool close_along_x = size.x() < size.y();
  grasp.width = close_along_x ? size.x() : size.y();
  if (grasp.width + 2 * kFingerClearance > 2 * PandaKinematics::kFingerMaxOpening) return false;
  const double height = object.box.max().z();
  const double grasp_z = std::max(0.5 * height, height - 0.03);
  // TCP axes: z down, y along the closing direction.
  const Eigen::Vector3d closing = close_along_x ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Matrix3d object_from_tcp_rotation;
  const Eigen::Vector3d z = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d y = closing;
  object_from_tcp_rotation << y.cross(z), y, z;
  const Eigen::Vector3d centre = object.box.center();
  const Rigid3d object_from_tcp(object_from_tcp_rotation, Eigen::Vector3d(centre.x(), centre.y(), grasp_z));
  grasp.base_from_tcp = base_from_table_object * object_from_tcp;
  // Of the two hand yaws (0 and 180 degrees), keep the one closer to the ready pose's.
  const Eigen::Vector3d ready_x = PandaKinematics::ToolCentrePoint(PandaKinematics::ReadyJoints()).rotation.col(0);
  if (grasp.base_from_tcp.rotation.col(0).dot(ready_x) < 0.0) {
    grasp.base_from_tcp.rotation = grasp.base_from_tcp.rotation * AxisAngleRotation(Eigen::Vector3d::UnitZ(), M_PI);
  }
  return true;
}

/// Places `placed[index]` at a random free spot of the table (clear of the others by 5 cm) with
/// a random yaw, trying up to `tries` spots; false when none was free.
bool PlaceFree(size_t index, std::vector<TableObject>& placed, int tries, Rng& rng) {
  for (int attempt = 0; attempt < tries; ++attempt) {
    const Eigen::Vector2d position(rng.Uniform(0.38, 0.64), rng.Uniform(-0.22, 0.22));
    bool clear = true;
    for (size_t other = 0; other < placed.size(); ++other) {
      if (other == index) continue;
      if ((placed[other].position - position).norm() < placed[other].radius + placed[index].radius + 0.05) clear = false;
    }
    if (clear) {
      placed[index].position = position;
      placed[index].yaw = rng.Uniform(-M_PI / 2, M_PI / 2);
      return true;
    }
  }
  return false;
}

/// The video's objects (its own list, or a draw from the script's candidates), each placed on
/// the table.
std::vector<TableObject> PlaceTableObjects(const FrankaScript& franka, const VideoSpec& spec, const std::string& file,
                                           AssetLibrary& assets, Rng& rng) {
  std::vector<std::string> names = spec.objects;
  if (names.empty()) {
    names = franka.objects;
    for (size_t i = names.size(); i > 1; --i) std::swap(names[i - 1], names[rng.UniformInt(0, i - 1)]);
    const int count = static_cast<int>(rng.UniformInt(franka.objects_per_video[0], franka.objects_per_video[1]));
    names.resize(std::min<size_t>(names.size(), count));
  }
  if (names.size() > 4) throw InputError(file, "videos[].objects", "expected at most 4 objects on the table");

  std::vector<TableObject> objects;
  for (const std::string& name : names) {
    const Asset& asset = assets.Get(name, file + ": franka.objects");
    TableObject object;
    object.name = name;
    object.box = BoundingBox(asset.mesh.vertices);
    object.radius = 0.5 * Eigen::Vector2d(object.box.sizes().x(), object.box.sizes().y()).norm();
    objects.push_back(object);
  }
  // Unplaced objects wait far off the table, so that they block no spot.
  for (size_t i = 0; i < objects.size(); ++i) objects[i].position = Eigen::Vector2d(100.0 + 10.0 * i, 0.0);
  for (size_t i = 0; i < objects.size(); ++i) {
    if (!PlaceFree(i, objects, 500, rng)) throw InputError(file, "franka.objects", "expected objects that fit on the table");
  }
  return objects;
}

/// Per frame: the arm's joints, the gripper's opening and every object's world pose.
struct ArmMotion {
  std::vector<std::vector<Rigid3d>> world_from_objects;  ///< per object, per frame
  std::vector<PandaJoints> joints;
  std::vector<double> opening;
};

/// Pick cycles: approach, descend, close, lift, carry, lower, open, retreat, return; objects
/// start at rest on the table. Raises build.max_grasp_error to the largest miss of a grasp or
/// a place.
ArmMotion PlanPickCycles(const FrankaScript& franka, const std::vector<TableObject>& objects, int frames, double dt,
                         const Rigid3d& world_from_base, Rng& rng, VideoBuild& build) {
  const double table_height = franka.table_height;
  ArmMotion motion;
  std::vector<std::vector<Rigid3d>>& world_from_objects = motion.world_from_objects;
  world_from_objects.resize(objects.size());
  for (size_t i = 0; i < objects.size(); ++i) {
    world_from_objects[i].assign(frames, TablePose(objects[i], table_height));
  }
  motion.joints.assign(frames, PandaKinematics::ReadyJoints());
  motion.opening.assign(frames, PandaKinematics::kFingerMaxOpening);
  std::vector<PandaJoints>& joints = motion.joints;
  std::vector<double>& opening = motion.opening;

  const Rigid3d ready_tcp = PandaKinematics::ToolCentrePoint(PandaKinematics::ReadyJoints());
  const int cycle_frames = static_cast<int>(franka.seconds_per_pick / dt);
  const int cycles = std::max(1, frames / std::max(cycle_frames, 1));
  std::vector<int> order(objects.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.UniformInt(0, i - 1)]);
  PandaJoints current = PandaKinematics::ReadyJoints();
  int frame = static_cast<int>(rng.UniformInt(0, std::max(0, frames / 20)));  // a short idle start
  for (int cycle = 0; cycle < cycles && frame < frames; ++cycle) {
    // The first graspable object in the shuffled order, cycling.
    int target = -1;
    Grasp grasp;
    for (size_t k = 0; k < order.size() && target < 0; ++k) {
      const int candidate = order[(cycle + k) % order.size()];
      const Rigid3d base_from_object = world_from_base.Inverse() * world_from_objects[candidate][frame];
      if (MakeGrasp(objects[candidate], base_from_object, grasp)) target = candidate;
    }
    if (target < 0) break;  // nothing graspable on this table: the arm stays at rest
    // Where to put it down: a free spot (the object's own old spot counts as occupied).
    std::vector<TableObject> placed = objects;
    for (size_t i = 0; i < objects.size(); ++i) {
      const Rigid3d& pose = world_from_objects[i][frame];
      placed[i].position = pose.translation.head<2>();
    }
    TableObject moved = placed[target];
    placed.push_back(moved);  // keep the pick spot occupied
    if (!PlaceFree(placed.size() - 1, placed, 500, rng)) break;
    TableObject destination = placed.back();
    destination.yaw = moved.yaw + rng.Uniform(-0.6, 0.6);
    Grasp place;
    if (!MakeGrasp(destination, world_from_base.Inverse() * TablePose(destination, table_height), place)) break;

    const Rigid3d above_grasp(grasp.base_from_tcp.rotation, grasp.base_from_tcp.translation + Eigen::Vector3d(0, 0, 0.15));
    const Rigid3d above_place(place.base_from_tcp.rotation, place.base_from_tcp.translation + Eigen::Vector3d(0, 0, 0.15));
    const double open_width = std::min(PandaKinematics::kFingerMaxOpening, 0.5 * grasp.width + kFingerClearance);
    struct Segment {
      Rigid3d to;
      double seconds;
      double opening_to;
      bool carrying;
    };
    const std::vector<Segment> segments = {
        {above_grasp, 1.6, open_width, false},      {grasp.base_from_tcp, 0.9, open_width, false},
        {grasp.base_from_tcp, 0.4, 0.5 * grasp.width, false},  // close on the object
        {above_grasp, 0.8, 0.5 * grasp.width, true}, {above_place, 1.4, 0.5 * grasp.width, true},
        {place.base_from_tcp, 0.9, 0.5 * grasp.width, true},
        {place.base_from_tcp, 0.4, open_width, false},  // release
        {above_place, 0.7, open_width, false},       {ready_tcp, 1.1, PandaKinematics::kFingerMaxOpening, false},
    };
    Rigid3d from = PandaKinematics::ToolCentrePoint(current);
    double from_opening = opening[std::min(frame, frames - 1)];
    Rigid3d tcp_from_object;
    bool attached = false;
    for (const Segment& segment : segments) {
      const int steps = std::max(1, static_cast<int>(std::round(segment.seconds / dt)));
      for (int step = 1; step <= steps && frame < frames; ++step, ++frame) {
        const double s = MinimumJerk(static_cast<double>(step) / steps);
        const Rigid3d base_from_tcp = Interpolate(from, segment.to, s);
        const auto solution = PandaKinematics::SolveIk(base_from_tcp, current);
        if (solution) current = *solution;
        joints[frame] = current;
        opening[frame] = from_opening + s * (segment.opening_to - from_opening);
        if (segment.carrying && !attached) {
          // Grasped: from now on the object rides with the tool centre point.
          const Rigid3d world_from_tcp = world_from_base * PandaKinematics::ToolCentrePoint(current);
          tcp_from_object = world_from_tcp.Inverse() * world_from_objects[target][frame];
          const Rigid3d reached = PandaKinematics::ToolCentrePoint(current);
          build.max_grasp_error = std::max(build.max_grasp_error, (reached.translation - grasp.base_from_tcp.translation).norm());
          attached = true;
        }
        if (attached && segment.carrying) {
          const Rigid3d world_from_object = world_from_base * PandaKinematics::ToolCentrePoint(current) * tcp_from_object;
          for (int later = frame; later < frames; ++later) world_from_objects[target][later] = world_from_object;
        }
        if (attached && !segment.carrying) {
          attached = false;  // released: it stays where it was put down
          const Rigid3d reached = PandaKinematics::ToolCentrePoint(current);
          build.max_grasp_error = std::max(build.max_grasp_error, (reached.translation - place.base_from_tcp.translation).norm());
        }
      }
      from = segment.to;
      from_opening = segment.opening_to;
    }
    for (int later = frame; later < frames; ++later) {
      joints[later] = current;
      opening[later] = PandaKinematics::kFingerMaxOpening;
    }
  }
  return motion;
}

/// The scene: floor, table, the arm (links, base, fingers), then the tracked objects.
void AddFrankaScene(const std::vector<TableObject>& objects, const ArmMotion& motion, int frames,
                    const Rigid3d& world_from_base, const Eigen::Vector3d& table_centre, const std::string& file,
                    AssetLibrary& assets, VideoBuild& build) {
  SceneDescription& description = build.description;
  const std::vector<PandaJoints>& joints = motion.joints;
  const std::vector<double>& opening = motion.opening;
  AddSceneObject(description, assets.Get("lab_floor", file), 0, {Rigid3d()});
  AddSceneObject(description, assets.Get("table", file), 0, {Rigid3d(Eigen::Matrix3d::Identity(), table_centre)});
  // The arm's parts in MakePandaLinks' order (links 1-7 and the hand in LinkFrames order, the base
  // last): procedural, or the meshes a script entry or --assets gives for them.
  std::vector<const Asset*> links;
  for (const Asset& link : MakePandaLinks()) links.push_back(&assets.Get(link.name, file));
  std::vector<std::vector<Rigid3d>> link_poses(links.size(), std::vector<Rigid3d>(frames));
  std::vector<Rigid3d> left_finger(frames), right_finger(frames);
  for (int f = 0; f < frames; ++f) {
    const auto frames_of_links = PandaKinematics::LinkFrames(joints[f]);
    for (size_t i = 0; i < 8; ++i) link_poses[i][f] = world_from_base * frames_of_links[i];
    link_poses[8][f] = world_from_base;
    const Rigid3d world_from_tcp = world_from_base * PandaKinematics::ToolCentrePoint(joints[f]);
    left_finger[f] = world_from_tcp * Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, opening[f], 0));
    right_finger[f] = world_from_tcp * Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), M_PI),
                                               Eigen::Vector3d(0, -opening[f], 0));
  }
  for (size_t i = 0; i < links.size(); ++i) AddSceneObject(description, *links[i], 0, link_poses[i]);
  build.arm_joints = joints;
  const Asset& finger = assets.Get("panda_finger", file);
  AddSceneObject(description, finger, 0, left_finger);
  AddSceneObject(description, finger, 0, right_finger);
  for (size_t i = 0; i < objects.size(); ++i) {
    AddSceneObject(description, assets.Get(objects[i].name, file), CatalogueObjectId(objects[i].name),
                   motion.world_from_objects[i]);
  }
}

/// The camera orbits the table centre through an arc, at a drawn height and radius.
void OrbitCamera(const FrankaScript& franka, int frames, const Eigen::Vector3d& table_centre, Rng& rng,
                 SceneDescription& description) {
  const double height = rng.Uniform(franka.camera_height.low, franka.camera_height.high);
  const double radius = rng.Uniform(franka.camera_radius.low, franka.camera_radius.high);
  const double arc = rng.Uniform(franka.camera_arc_deg.low, franka.camera_arc_deg.high) * M_PI / 180.0;
  const double direction = rng.Uniform() < 0.5 ? -1.0 : 1.0;
  // Centred beside the table, so that the arm's reach crosses the view of the objects.
  const double side = rng.Uniform() < 0.5 ? -M_PI / 2 : M_PI / 2;
  const double start = side + rng.Uniform(-M_PI / 4, M_PI / 4) - direction * arc / 2;
  description.world_from_cam.resize(frames);
  for (int f = 0; f < frames; ++f) {
    const double angle = start + direction * arc * MinimumJerk(static_cast<double>(f) / std::max(frames - 1, 1));
    const Eigen::Vector3d eye = table_centre + Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.0);
    description.world_from_cam[f] = LookAt(Eigen::Vector3d(eye.x(), eye.y(), height), table_centre + Eigen::Vector3d(0, 0, 0.08));
  }
}

}  // namespace

void BuildFrankaVideo(const ScenarioScript& script, const VideoSpec& spec, uint64_t seed, AssetLibrary& assets,
                      VideoBuild& build) {
  const FrankaScript& franka = script.franka;
  const std::string file = script.source.string();
  const int frames = spec.frames > 0 ? spec.frames : franka.frames;
  const double dt = 1.0 / script.frame_rate_hz;
  Rng rng(seed);
  const Rigid3d world_from_base(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, franka.table_height));
  const Eigen::Vector3d table_centre(0.5, 0.0, franka.table_height);

  const std::vector<TableObject> objects = PlaceTableObjects(franka, spec, file, assets, rng);
  const ArmMotion motion = PlanPickCycles(franka, objects, frames, dt, world_from_base, rng, build);
  AddFrankaScene(objects, motion, frames, world_from_base, table_centre, file, assets, build);
  OrbitCamera(franka, frames, table_centre, rng, build.description);
}

}  // namespace rrbench
