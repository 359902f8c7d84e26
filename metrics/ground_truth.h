#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/rigid3.h"

namespace rrbench::metrics {

/// One image of one tracking episode: the ground-truth pose and how visible the object is.
struct GtFrame {
  int im_id = 0;
  Rigid3d cam_from_obj;      ///< metres
  double visib_fract = 0.0;  ///< from scene_gt_info.json
  /// scene_gt_info.json's bbox_visib: [x, y, width, height] of the visible mask, pixels
  /// (width -1 or 0 when nothing is visible).
  std::array<int, 4> bbox_visib = {-1, -1, -1, -1};
  /// cam_t_m2c exactly as scene_gt.json writes it (millimetres); empty for a pose not read from
  /// a file (then 1000 * cam_from_obj.translation stands in).
  std::optional<Eigen::Vector3d> file_translation_mm = std::nullopt;
};

/// A tracking episode with the ground truth of each of its images that has one.
struct GtEpisode {
  int scene_id = 0;
  std::string family;
  EpisodeInfo info;
  std::vector<GtFrame> frames;  ///< ascending im_id, within [first_image, last_image]
};

/// A lost-reappear event with the scene and family it belongs to.
struct GtEvent {
  int scene_id = 0;
  std::string family;
  LostReappearEvent info;
};

/// What the evaluation needs of a benchmark, independent of any method. Families and objects
/// in the order of benchmark.json (the order tables use).
struct GroundTruth {
  std::vector<std::string> families;
  std::map<int, ObjectInfo> objects;  ///< by obj_id
  std::vector<GtEpisode> episodes;
  std::vector<GtEvent> events;
  /// Near-rotations of the scenes' scene_gt.json and scene_camera.json projected onto the nearest
  /// rotation when read (BopScene::rotations_projected, summed).
  int rotations_projected = 0;
  /// Episode images left out because the target list does not name them (0 without a list).
  int images_outside_targets = 0;
};

/// `bench_dir`/<family>/<scene_id, 6 digits>: the folder of one scene.
std::filesystem::path SceneDir(const std::filesystem::path& bench_dir, const std::string& family, int scene_id);

/// Where LoadGroundTruth finds the annotation of a benchmark's data.
struct GroundTruthSources {
  /// benchmark.json, and per scene episodes.json and scene_gt_info.json, are read from here
  /// (same layout as the benchmark); "" = the benchmark folder itself. A plain BOP dataset's
  /// derived annotation (dataset/annotation/split_annotation.h) lives in a folder of its own.
  std::filesystem::path annotation_dir;
  /// A BOP target list (test_targets_bop19.json, dataset/bop/bop_targets.h); when set, only the
  /// episode images it lists for the episode's object keep their ground truth (the others are
  /// left out as images without a pose: not evaluated, skipped in event windows). "" = none.
  std::filesystem::path targets_file;
};

/// Reads benchmark.json and, for every scene of every family, scene_gt.json,
/// scene_gt_info.json (required: visibility decides the evaluated frames) and episodes.json
/// (the annotation files from `sources.annotation_dir` when set).
/// Throws InputError naming the file for a missing file or field, an episode whose object or
/// gt index is not in scene_gt.json, or an object not listed in benchmark.json's objects.
GroundTruth LoadGroundTruth(const std::filesystem::path& bench_dir, const GroundTruthSources& sources = {});

/// The method-independent part of the ground truth that the scoring stage needs (families,
/// objects, events; not the episodes' poses), written beside the frame errors so that tables can
/// be rebuilt without the benchmark: `{"families": [...], "objects": {"1": {"name", "family"}},
/// "events": [{"scene_id", "family", "event_id", "obj_id", "gt_index", "episode_id",
/// "last_visible_image", "reappear_image", "kind"}]}`.
void WriteScoringContext(const GroundTruth& truth, const std::filesystem::path& path);
/// Inverse of WriteScoringContext (episodes left empty); throws InputError naming the file.
GroundTruth ReadScoringContext(const std::filesystem::path& path);

}  // namespace rrbench::metrics
