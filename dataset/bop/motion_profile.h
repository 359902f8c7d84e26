#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"

namespace rrbench {

/// Order statistics of a sample: nearest-rank percentiles (the value at position
/// ceil(q * count) of the sorted sample, q = 0.1, 0.5, 0.9) and the maximum; all 0 when empty.
struct Distribution {
  int count = 0;
  double p10 = 0.0, median = 0.0, p90 = 0.0, max = 0.0;

  static Distribution Of(std::vector<double> values);
  nlohmann::ordered_json ToJson() const;
  /// Reads ToJson's object; throws InputError naming `source` and the key path `path` when a
  /// member is missing or ill-typed (count an integer >= 0, the others finite numbers).
  static Distribution FromJson(const nlohmann::json& json, const std::string& source = "motion profile",
                               const std::string& path = "");
};

/// How an object moves in the camera over the frames of its episodes (docs/scenarios.md,
/// "Motion profile"). Between consecutive images f, f + 1 of an episode, with T = cam_from_obj:
/// - rotation_deg: the angle of R(f + 1) R(f)^T, degrees per frame;
/// - translation_m: |t(f + 1) - t(f)|, metres per frame;
/// - image_motion_px: distance between the centres of the visible boxes (bbox_visib), pixels per
///   frame, over pairs where the object has visible pixels in both images.
/// Per image of an episode:
/// - box_px: sqrt(width * height) of the visible box, over images where something is visible;
/// - visib_fract: BOP's visible fraction, over every image.
struct MotionProfile {
  Distribution rotation_deg, translation_m, image_motion_px, box_px, visib_fract;

  nlohmann::ordered_json ToJson() const;
  /// Reads ToJson's object (five distributions; other members are ignored); throws InputError
  /// naming `source` and the key path.
  static MotionProfile FromJson(const nlohmann::json& json, const std::string& source = "motion profile",
                                const std::string& path = "");
};

/// The raw per-frame values behind a MotionProfile, so that episodes pool into families.
struct MotionSamples {
  std::vector<double> rotation_deg, translation_m, image_motion_px, box_px, visib_fract;
  void Append(const MotionSamples& other);
  MotionProfile Profile() const;
};

/// The samples of one episode of a scene (its gt_index, images first_image..last_image).
/// Images without a ground-truth entry for the instance are skipped; without scene_gt_info
/// entries (a BOP scene may lack the file) only rotation and translation are measured.
MotionSamples EpisodeMotion(const BopScene& scene, const EpisodeInfo& episode);

/// Profile of every family of a benchmark from its scene folders: {"family": {..profile..,
/// "episodes": [{"scene_id", "episode_id", "obj_id", ..profile..}]}} in family order.
/// Throws InputError when a scene folder does not read.
nlohmann::ordered_json ComputeMotionProfiles(const std::filesystem::path& bench_dir, const BenchmarkInfo& info);

/// The profiles benchmark.json holds (each family's "motion_profile", written by the generator),
/// or ComputeMotionProfiles when a benchmark made before the profile existed has none. Throws
/// InputError naming benchmark.json and the key path when a stored profile is not as written.
nlohmann::ordered_json BenchmarkMotionProfiles(const std::filesystem::path& bench_dir, const BenchmarkInfo& info);

/// The profiles as Markdown tables: one row per family, then one per episode.
std::string MotionProfilesToMarkdown(const nlohmann::ordered_json& profiles);

}  // namespace rrbench
