#include "dataset/scenarios/scenario_script.h"

#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

#ifndef RRBENCH_SCENES_DIR
#define RRBENCH_SCENES_DIR "scenes"
#endif

namespace rrbench {
namespace {

Range ReadRange(const JsonReader& reader) {
  const std::vector<double> values = reader.Numbers(2);
  if (values[0] > values[1]) reader.Fail("expected [low, high] with low <= high");
  return Range{values[0], values[1]};
}

std::array<int, 2> ReadIntRange(const JsonReader& reader) {
  const std::vector<int> values = reader.Ints();
  if (values.size() != 2 || values[0] > values[1]) reader.Fail("expected [low, high] integers with low <= high");
  return {values[0], values[1]};
}

// Frames per video: at least 2; at most kMaxFrames (about 55 minutes at 30 Hz, far beyond any
// benchmark video), so that a script asking for 2147483647 frames is refused here rather than
// allocating per frame in the generator (issue 16, docs/fuzzing.md).
constexpr int kMaxFrames = 100000;

void CheckFrameCount(const JsonReader& reader, int frames) {
  if (frames < 2 || frames > kMaxFrames) {
    reader.Fail("expected 2 to " + std::to_string(kMaxFrames) + " frames, got " + std::to_string(frames));
  }
}

int ReadFrameCount(const JsonReader& reader) {
  const int frames = reader.Int();
  CheckFrameCount(reader, frames);
  return frames;
}

std::vector<std::string> ReadStrings(const JsonReader& reader, bool allow_empty = false) {
  std::vector<std::string> strings;
  for (size_t i = 0; i < reader.Size(); ++i) strings.push_back(reader[i].String());
  if (strings.empty() && !allow_empty) reader.Fail("expected a non-empty list");
  return strings;
}

void RequirePositive(const JsonReader& reader, double value) {
  if (!(value > 0.0)) reader.Fail("expected a positive number");
}

void RequireNonNegativeRange(const JsonReader& reader, const Range& range) {
  if (range.low < 0.0) reader.Fail("expected non-negative values");
}

void ReadCamera(const JsonReader& reader, CameraScript& camera) {
  reader.RejectUnknownKeys({"width", "height", "vertical_fov_deg"});
  if (reader.Has("width")) camera.width = reader["width"].Int();
  if (reader.Has("height")) camera.height = reader["height"].Int();
  if (reader.Has("vertical_fov_deg")) camera.vertical_fov_deg = reader["vertical_fov_deg"].Number();
  if (camera.width <= 0 || camera.height <= 0) reader.Fail("expected a positive image size");
  if (!(camera.vertical_fov_deg > 1.0 && camera.vertical_fov_deg < 170.0)) {
    reader["vertical_fov_deg"].Fail("expected a field of view in (1, 170) degrees");
  }
}

void ReadAnnotation(const JsonReader& reader, EventAnnotationOptions& options, const std::string& file) {
  reader.RejectUnknownKeys({"lost_below", "visible_above", "min_pixels", "min_lost_frames", "well_visible_above",
                            "well_visible_pixels", "well_visible_frames", "out_of_view_share",
                            "frames_after_reappear"});
  if (reader.Has("lost_below")) options.lost_below = reader["lost_below"].Number();
  if (reader.Has("visible_above")) options.visible_above = reader["visible_above"].Number();
  if (reader.Has("min_pixels")) options.min_pixels = reader["min_pixels"].Int();
  if (reader.Has("min_lost_frames")) options.min_lost_frames = reader["min_lost_frames"].Int();
  if (reader.Has("well_visible_above")) options.well_visible_above = reader["well_visible_above"].Number();
  if (reader.Has("well_visible_pixels")) options.well_visible_pixels = reader["well_visible_pixels"].Int();
  if (reader.Has("well_visible_frames")) options.well_visible_frames = reader["well_visible_frames"].Int();
  if (reader.Has("out_of_view_share")) options.out_of_view_share = reader["out_of_view_share"].Number();
  if (reader.Has("frames_after_reappear")) options.frames_after_reappear = reader["frames_after_reappear"].Int();
  options.Check(file + ": " + reader.path());
}

void ReadFranka(const JsonReader& reader, FrankaScript& script) {
  reader.RejectUnknownKeys({"frames", "objects", "objects_per_video", "camera_height", "camera_arc_deg",
                            "camera_radius", "table_height", "seconds_per_pick"});
  if (reader.Has("frames")) script.frames = ReadFrameCount(reader["frames"]);
  if (reader.Has("objects")) script.objects = ReadStrings(reader["objects"]);
  if (reader.Has("objects_per_video")) script.objects_per_video = ReadIntRange(reader["objects_per_video"]);
  if (script.objects_per_video[0] < 1) reader["objects_per_video"].Fail("expected at least one object");
  if (reader.Has("camera_height")) script.camera_height = ReadRange(reader["camera_height"]);
  if (reader.Has("camera_arc_deg")) script.camera_arc_deg = ReadRange(reader["camera_arc_deg"]);
  if (reader.Has("camera_radius")) script.camera_radius = ReadRange(reader["camera_radius"]);
  if (reader.Has("table_height")) script.table_height = reader["table_height"].Number();
  if (reader.Has("seconds_per_pick")) script.seconds_per_pick = reader["seconds_per_pick"].Number();
  if (script.camera_radius.low <= 0.0) reader["camera_radius"].Fail("expected a positive radius");
  if (reader.Has("seconds_per_pick")) RequirePositive(reader["seconds_per_pick"], script.seconds_per_pick);
}

void ReadDrone(const JsonReader& reader, DroneScript& script) {
  reader.RejectUnknownKeys({"frames", "drones", "layouts", "gates", "max_speed", "max_acceleration",
                            "max_body_rate_deg_s", "max_yaw_rate_deg_s", "course_radius",
                            "flight_height", "pillars", "camera_lag_s", "shake_deg", "camera_height"});
  if (reader.Has("frames")) {
    script.frames = ReadIntRange(reader["frames"]);
    for (size_t i = 0; i < 2; ++i) CheckFrameCount(reader["frames"][i], script.frames[i]);
  }
  if (reader.Has("drones")) script.drones = ReadStrings(reader["drones"]);
  if (reader.Has("layouts")) {
    script.layouts = ReadStrings(reader["layouts"]);
    for (size_t i = 0; i < script.layouts.size(); ++i) {
      const std::string& layout = script.layouts[i];
      if (layout != "linear" && layout != "orbital" && layout != "figure_eight") {
        reader["layouts"][i].Fail("expected linear, orbital or figure_eight");
      }
    }
  }
  if (reader.Has("gates")) script.gates = ReadIntRange(reader["gates"]);
  if (script.gates[0] < 1) reader["gates"].Fail("expected at least one gate (the course is empty)");
  if (reader.Has("max_speed")) script.limits.max_speed = reader["max_speed"].Number();
  if (reader.Has("max_acceleration")) script.limits.max_acceleration = reader["max_acceleration"].Number();
  if (!(script.limits.max_speed > 0.0)) reader["max_speed"].Fail("expected a positive speed in m/s");
  if (!(script.limits.max_acceleration > 0.0)) reader["max_acceleration"].Fail("expected a positive acceleration in m/s^2");
  if (reader.Has("max_body_rate_deg_s")) script.max_body_rate_deg_s = reader["max_body_rate_deg_s"].Number();
  if (reader.Has("max_yaw_rate_deg_s")) script.max_yaw_rate_deg_s = reader["max_yaw_rate_deg_s"].Number();
  if (!(script.max_yaw_rate_deg_s > 0.0)) reader["max_yaw_rate_deg_s"].Fail("expected a positive rate in deg/s");
  if (!(script.max_body_rate_deg_s > script.max_yaw_rate_deg_s)) {
    reader["max_body_rate_deg_s"].Fail("expected a rate in deg/s above max_yaw_rate_deg_s");
  }
  if (reader.Has("course_radius")) script.course_radius = ReadRange(reader["course_radius"]);
  if (script.course_radius.low <= 0.0) reader["course_radius"].Fail("expected a positive radius");
  if (reader.Has("flight_height")) script.flight_height = ReadRange(reader["flight_height"]);
  if (reader.Has("pillars")) script.pillars = reader["pillars"].Int();
  if (script.pillars < 0) reader["pillars"].Fail("expected a count >= 0");
  if (reader.Has("camera_lag_s")) script.camera_lag_s = ReadRange(reader["camera_lag_s"]);
  if (reader.Has("camera_lag_s")) RequireNonNegativeRange(reader["camera_lag_s"], script.camera_lag_s);
  if (reader.Has("shake_deg")) script.shake_deg = reader["shake_deg"].Number();
  if (script.shake_deg < 0.0) reader["shake_deg"].Fail("expected a value >= 0");
  if (reader.Has("camera_height")) script.camera_height = reader["camera_height"].Number();
}

void ReadDingo(const JsonReader& reader, DingoScript& script) {
  reader.RejectUnknownKeys({"frames", "robots", "colors", "scene_radius", "obstacles", "max_obstacle_height",
                            "robot_speed", "camera_height", "camera_orbit_deg"});
  if (reader.Has("frames")) script.frames = ReadFrameCount(reader["frames"]);
  if (reader.Has("robots")) script.robots = reader["robots"].Int();
  if (reader.Has("colors")) script.colors = ReadStrings(reader["colors"]);
  if (script.robots < 1 || script.robots > static_cast<int>(script.colors.size())) {
    reader.Fail("expected 1 to " + std::to_string(script.colors.size()) + " robots (one colour each)");
  }
  if (reader.Has("scene_radius")) script.scene_radius = reader["scene_radius"].Number();
  if (!(script.scene_radius > 1.0)) reader["scene_radius"].Fail("expected a radius above 1 m");
  if (reader.Has("obstacles")) script.obstacles = ReadIntRange(reader["obstacles"]);
  if (script.obstacles[0] < 0) reader["obstacles"].Fail("expected counts >= 0");
  if (reader.Has("max_obstacle_height")) script.max_obstacle_height = reader["max_obstacle_height"].Number();
  if (!(script.max_obstacle_height > 0.0)) reader["max_obstacle_height"].Fail("expected a positive height");
  if (reader.Has("robot_speed")) script.robot_speed = reader["robot_speed"].Number();
  if (!(script.robot_speed > 0.0)) reader["robot_speed"].Fail("expected a positive speed in m/s");
  if (reader.Has("camera_height")) script.camera_height = ReadRange(reader["camera_height"]);
  if (reader.Has("camera_orbit_deg")) script.camera_orbit_deg = ReadRange(reader["camera_orbit_deg"]);
}

ScenarioScript ParseScript(const nlohmann::json& document, const std::filesystem::path& path) {
  const JsonReader root(document, path.string());
  root.RejectUnknownKeys({"family", "frame_rate_hz", "camera", "sensor", "annotation", "assets", "franka", "drone", "dingo"});
  ScenarioScript script;
  script.source = path;
  script.family = root["family"].String();
  if (script.family != "franka" && script.family != "drone" && script.family != "dingo") {
    root["family"].Fail("expected franka, drone or dingo");
  }
  for (const char* section : {"franka", "drone", "dingo"}) {
    if (root.Has(section) && script.family != section) {
      root[section].Fail("unknown key for family " + script.family + " (expected a \"" + script.family + "\" section)");
    }
  }
  if (root.Has("frame_rate_hz")) script.frame_rate_hz = root["frame_rate_hz"].Number();
  if (!(script.frame_rate_hz > 0.0)) root["frame_rate_hz"].Fail("expected a positive frame rate");
  if (root.Has("camera")) ReadCamera(root["camera"], script.camera);
  if (root.Has("sensor")) script.sensor = SensorModel::FromJson(document["sensor"], path.string());
  if (root.Has("annotation")) ReadAnnotation(root["annotation"], script.annotation, path.string());
  if (root.Has("assets")) {
    const JsonReader assets = root["assets"];
    assets.ExpectObject();
    for (const auto& item : document["assets"].items()) {
      const JsonReader entry = assets[item.key()];
      script.asset_files[item.key()] = ParseAssetSpec(entry, path.parent_path());
    }
  }
  if (root.Has("franka")) ReadFranka(root["franka"], script.franka);
  if (root.Has("drone")) ReadDrone(root["drone"], script.drone);
  if (root.Has("dingo")) ReadDingo(root["dingo"], script.dingo);
  return script;
}

}  // namespace

Intrinsics CameraScript::ToIntrinsics() const {
  Intrinsics intrinsics;
  intrinsics.width = width;
  intrinsics.height = height;
  intrinsics.fy = 0.5 * height / std::tan(0.5 * vertical_fov_deg * M_PI / 180.0);
  intrinsics.fx = intrinsics.fy;
  intrinsics.cx = 0.5 * (width - 1);
  intrinsics.cy = 0.5 * (height - 1);
  return intrinsics;
}

ScenarioScript ReadScenarioScript(const std::filesystem::path& path) {
  return ParseScript(ReadJsonFile(path), path);
}

Preset ReadPreset(const std::filesystem::path& path) {
  const nlohmann::json document = ReadJsonFile(path);
  const JsonReader root(document, path.string());
  root.RejectUnknownKeys({"preset", "seed", "families"});
  Preset preset;
  preset.source = path;
  preset.name = root["preset"].String();
  preset.seed = root["seed"].UInt64();
  const JsonReader families = root["families"];
  if (families.Size() == 0) families.Fail("expected at least one family");
  // Scene ids number the videos of all families from 1 and name folders with six digits.
  constexpr size_t kMaxVideos = 999999;
  size_t total_videos = 0;
  for (size_t i = 0; i < families.Size(); ++i) {
    const JsonReader entry = families[i];
    entry.RejectUnknownKeys({"script", "videos"});
    PresetFamily family;
    const std::filesystem::path script_path = path.parent_path() / entry["script"].String();
    std::error_code error;
    if (!std::filesystem::exists(script_path, error)) {
      entry["script"].Fail("expected an existing scenario script (" + script_path.string() + " is missing)");
    }
    family.script = ReadScenarioScript(script_path);
    for (const PresetFamily& other : preset.families) {
      if (other.script.family == family.script.family) entry["script"].Fail("expected one entry per family");
    }
    const JsonReader videos = entry["videos"];
    const size_t earlier_videos = total_videos;
    if (videos.value().is_number_integer()) {
      const int count = videos.Int();
      if (count < 1) videos.Fail("expected at least one video");
      if (static_cast<size_t>(count) > kMaxVideos - earlier_videos) {
        videos.Fail("expected at most " + std::to_string(kMaxVideos) + " videos in all (six-digit scene ids), " +
                    std::to_string(earlier_videos) + " before this family");
      }
      family.videos.resize(count);
    } else {
      if (videos.Size() == 0) videos.Fail("expected at least one video");
      for (size_t v = 0; v < videos.Size(); ++v) {
        const JsonReader spec = videos[v];
        spec.RejectUnknownKeys({"objects", "layout", "frames", "variant"});
        VideoSpec video;
        if (spec.Has("objects")) video.objects = ReadStrings(spec["objects"]);
        if (spec.Has("layout")) video.layout = spec["layout"].String();
        if (spec.Has("frames")) video.frames = ReadFrameCount(spec["frames"]);
        if (spec.Has("variant")) video.variant = spec["variant"].Int();
        if (video.variant < 0) spec["variant"].Fail("expected a non-negative integer");
        family.videos.push_back(video);
      }
      if (family.videos.size() > kMaxVideos - earlier_videos) {
        videos.Fail("expected at most " + std::to_string(kMaxVideos) + " videos in all (six-digit scene ids), " +
                    std::to_string(earlier_videos) + " before this family");
      }
    }
    total_videos += family.videos.size();
    preset.families.push_back(std::move(family));
  }
  return preset;
}

std::filesystem::path ResolvePresetPath(const std::string& name_or_path) {
  if (name_or_path == "mini" || name_or_path == "dev" || name_or_path == "full") {
    return std::filesystem::path(RRBENCH_SCENES_DIR) / (name_or_path + ".json");
  }
  return name_or_path;
}

}  // namespace rrbench
