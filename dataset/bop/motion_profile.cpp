#include "dataset/bop/motion_profile.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dataset/core/json_io.h"


namespace rrbench {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

double RotationAngleDeg(const Eigen::Matrix3d& rotation) {
  const double cosine = std::clamp(0.5 * (rotation.trace() - 1.0), -1.0, 1.0);
  return std::acos(cosine) * 180.0 / M_PI;
}

bool HasVisibleBox(const GtInfo& info) { return info.px_count_visib > 0 && info.bbox_visib[2] > 0 && info.bbox_visib[3] > 0; }

Eigen::Vector2d BoxCentre(const std::array<int, 4>& box) {
  return Eigen::Vector2d(box[0] + 0.5 * box[2], box[1] + 0.5 * box[3]);
}

std::string Fixed(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

std::string Triple(const Json& distribution, double scale, int digits) {
  return Fixed(scale * distribution["median"].get<double>(), digits) + " / " +
         Fixed(scale * distribution["p90"].get<double>(), digits) + " / " +
         Fixed(scale * distribution["max"].get<double>(), digits);
}

std::string Row(const std::string& label, const Json& profile) {
  return "| " + label + " | " + Triple(profile["rotation_deg"], 1.0, 1) + " | " +
         Triple(profile["translation_m"], 100.0, 1) + " | " + Triple(profile["image_motion_px"], 1.0, 1) + " | " +
         Fixed(profile["box_px"]["p10"].get<double>(), 0) + " / " + Fixed(profile["box_px"]["median"].get<double>(), 0) +
         " / " + Fixed(profile["box_px"]["p90"].get<double>(), 0) + " | " +
         Fixed(profile["visib_fract"]["p10"].get<double>(), 2) + " / " +
         Fixed(profile["visib_fract"]["median"].get<double>(), 2) + " / " +
         Fixed(profile["visib_fract"]["p90"].get<double>(), 2) + " |\n";
}

}  // namespace

Distribution Distribution::Of(std::vector<double> values) {
  Distribution distribution;
  distribution.count = static_cast<int>(values.size());
  if (values.empty()) return distribution;
  std::sort(values.begin(), values.end());
  auto rank = [&](double q) {
    const size_t position = static_cast<size_t>(std::ceil(q * values.size()));
    return values[std::clamp<size_t>(position, 1, values.size()) - 1];
  };
  distribution.p10 = rank(0.1);
  distribution.median = rank(0.5);
  distribution.p90 = rank(0.9);
  distribution.max = values.back();
  return distribution;
}

nlohmann::ordered_json Distribution::ToJson() const {
  return {{"count", count}, {"p10", p10}, {"median", median}, {"p90", p90}, {"max", max}};
}

Distribution Distribution::FromJson(const nlohmann::json& json, const std::string& source, const std::string& path) {
  const JsonReader reader(json, source, path);
  reader.ExpectObject();
  Distribution distribution;
  distribution.count = reader["count"].Int();
  if (distribution.count < 0) reader["count"].Fail("expected a count >= 0");
  distribution.p10 = reader["p10"].Number();
  distribution.median = reader["median"].Number();
  distribution.p90 = reader["p90"].Number();
  distribution.max = reader["max"].Number();
  return distribution;
}

nlohmann::ordered_json MotionProfile::ToJson() const {
  return {{"rotation_deg", rotation_deg.ToJson()},
          {"translation_m", translation_m.ToJson()},
          {"image_motion_px", image_motion_px.ToJson()},
          {"box_px", box_px.ToJson()},
          {"visib_fract", visib_fract.ToJson()}};
}

MotionProfile MotionProfile::FromJson(const nlohmann::json& json, const std::string& source, const std::string& path) {
  const JsonReader reader(json, source, path);
  reader.ExpectObject();
  auto distribution = [&](const char* key) {
    return Distribution::FromJson(reader[key].value(), source, reader[key].path());
  };
  MotionProfile profile;
  profile.rotation_deg = distribution("rotation_deg");
  profile.translation_m = distribution("translation_m");
  profile.image_motion_px = distribution("image_motion_px");
  profile.box_px = distribution("box_px");
  profile.visib_fract = distribution("visib_fract");
  return profile;
}

void MotionSamples::Append(const MotionSamples& other) {
  auto add = [](std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); };
  add(rotation_deg, other.rotation_deg);
  add(translation_m, other.translation_m);
  add(image_motion_px, other.image_motion_px);
  add(box_px, other.box_px);
  add(visib_fract, other.visib_fract);
}

MotionProfile MotionSamples::Profile() const {
  return {Distribution::Of(rotation_deg), Distribution::Of(translation_m), Distribution::Of(image_motion_px),
          Distribution::Of(box_px), Distribution::Of(visib_fract)};
}

MotionSamples EpisodeMotion(const BopScene& scene, const EpisodeInfo& episode) {
  MotionSamples samples;
  const GtPose* previous_pose = nullptr;
  const GtInfo* previous_info = nullptr;
  int previous_image = 0;
  for (int image = episode.first_image; image <= episode.last_image; ++image) {
    const auto gt = scene.gt.find(image);
    if (gt == scene.gt.end() || episode.gt_index >= static_cast<int>(gt->second.size())) {
      previous_pose = nullptr;
      continue;
    }
    const auto info = scene.gt_info.find(image);
    const GtInfo* visibility = info != scene.gt_info.end() && episode.gt_index < static_cast<int>(info->second.size())
                                   ? &info->second[episode.gt_index]
                                   : nullptr;
    const GtPose& pose = gt->second[episode.gt_index];
    if (visibility != nullptr) {
      samples.visib_fract.push_back(visibility->visib_fract);
      if (HasVisibleBox(*visibility)) {
        samples.box_px.push_back(std::sqrt(static_cast<double>(visibility->bbox_visib[2]) * visibility->bbox_visib[3]));
      }
    }
    if (previous_pose != nullptr && previous_image == image - 1) {
      samples.rotation_deg.push_back(
          RotationAngleDeg(pose.cam_from_obj.rotation * previous_pose->cam_from_obj.rotation.transpose()));
      samples.translation_m.push_back((pose.cam_from_obj.translation - previous_pose->cam_from_obj.translation).norm());
      if (visibility != nullptr && previous_info != nullptr && HasVisibleBox(*visibility) && HasVisibleBox(*previous_info)) {
        samples.image_motion_px.push_back((BoxCentre(visibility->bbox_visib) - BoxCentre(previous_info->bbox_visib)).norm());
      }
    }
    previous_pose = &pose;
    previous_info = visibility;
    previous_image = image;
  }
  return samples;
}

nlohmann::ordered_json ComputeMotionProfiles(const fs::path& bench_dir, const BenchmarkInfo& info) {
  Json profiles = Json::object();
  for (const FamilyInfo& family : info.families) {
    MotionSamples pooled;
    Json episodes = Json::array();
    for (int scene_id : family.scene_ids) {
      const fs::path scene_dir = bench_dir / family.name / BopIdName(scene_id);
      const BopScene scene = ReadBopScene(scene_dir);
      for (const EpisodeInfo& episode : ReadSceneEpisodes(scene_dir).episodes) {
        const MotionSamples samples = EpisodeMotion(scene, episode);
        pooled.Append(samples);
        Json entry = {{"scene_id", scene_id}, {"episode_id", episode.episode_id}, {"obj_id", episode.obj_id}};
        const Json profile = samples.Profile().ToJson();
        for (const auto& item : profile.items()) entry[item.key()] = item.value();
        episodes.push_back(entry);
      }
    }
    Json entry = pooled.Profile().ToJson();
    entry["episodes"] = episodes;
    profiles[family.name] = entry;
  }
  return profiles;
}

nlohmann::ordered_json BenchmarkMotionProfiles(const fs::path& bench_dir, const BenchmarkInfo& info) {
  const bool stored = std::all_of(info.families.begin(), info.families.end(),
                                  [](const FamilyInfo& family) { return family.extra.contains("motion_profile"); });
  if (!stored) return ComputeMotionProfiles(bench_dir, info);
  // The stored profiles are checked as the generator writes them (a family profile with an
  // "episodes" list of scene_id, episode_id, obj_id and a profile each), so that a corrupt or
  // hand-edited benchmark.json is one InputError, not a crash in whatever prints them.
  const std::string file = (bench_dir / "benchmark.json").string();
  Json profiles = Json::object();
  for (size_t i = 0; i < info.families.size(); ++i) {
    const FamilyInfo& family = info.families[i];
    const nlohmann::json& stored = family.extra.at("motion_profile");
    const JsonReader profile(stored, file, "families[" + std::to_string(i) + "].motion_profile");
    MotionProfile::FromJson(stored, file, profile.path());
    const JsonReader episodes = profile["episodes"];
    for (size_t e = 0; e < episodes.Size(); ++e) {
      const JsonReader episode = episodes[e];
      for (const char* key : {"scene_id", "episode_id", "obj_id"}) episode[key].Int();
      MotionProfile::FromJson(episode.value(), file, episode.path());
    }
    profiles[family.name] = stored;
  }
  return profiles;
}

std::string MotionProfilesToMarkdown(const nlohmann::ordered_json& profiles) {
  const std::string header =
      "| %s | rotation (deg/frame) | translation (cm/frame) | box centre (px/frame) | box size (px) p10 / median / p90 | "
      "visib_fract p10 / median / p90 |\n|---|---:|---:|---:|---:|---:|\n";
  auto table_header = [&](const std::string& first) {
    std::string text = header;
    text.replace(text.find("%s"), 2, first);
    return text;
  };
  std::string text = "Median / p90 / max per frame, in the camera, over the frames of the episodes.\n\n";
  text += table_header("Subset");
  for (const auto& family : profiles.items()) text += Row(family.key(), family.value());
  text += "\n" + table_header("Episode (subset, scene, obj_id)");
  for (const auto& family : profiles.items()) {
    for (const auto& episode : family.value()["episodes"]) {
      text += Row(family.key() + " " + std::to_string(episode["scene_id"].get<int>()) + " obj " +
                      std::to_string(episode["obj_id"].get<int>()),
                  episode);
    }
  }
  return text;
}

}  // namespace rrbench
