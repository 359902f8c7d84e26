#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dataset/annotation/visibility_events.h"
#include "dataset/bop/benchmark_info.h"

namespace rrbench {

/// Where `rrbench track`, `eval` and `overlay` find a benchmark's data and its annotation.
///
/// The data (scene_camera.json, scene_gt.json, rgb/ or gray/, depth/, models/) is read from
/// `data_dir`/<family>/<scene_id>/ and `data_dir`/models/; the annotation (benchmark.json, and per
/// scene episodes.json, scene_gt_info.json and the episodes' first-frame visible masks in
/// mask_visib/) from the same paths under `annotation_dir`. For a benchmark of rrbench's
/// generator both are the benchmark folder; for a plain BOP dataset the annotation is derived
/// (DeriveSplitAnnotation) into a folder of its own.
struct BenchmarkSource {
  std::filesystem::path data_dir;
  std::filesystem::path annotation_dir;
  bool derived = false;
};

/// A plain BOP dataset on disk: `root` holds models/ (models_info.json, obj_NNNNNN.ply) and the
/// split folders (`splits`, e.g. "test"), each holding scene folders NNNNNN with
/// scene_camera.json and scene_gt.json.
struct BopSplitLayout {
  std::filesystem::path root;
  std::vector<std::string> splits;
};

/// The layout of `path`: a split folder (it holds scene folders; root = its parent, one split) or a
/// dataset folder (it holds split folders, every one that holds scene folders, in name order;
/// root = `path`). Throws InputError naming `path` when it is neither, when root has no
/// models/models_info.json, or when two splits share a scene id (one results file names scenes
/// by id alone: pass one split folder).
BopSplitLayout FindBopSplits(const std::filesystem::path& path);

/// Options of DeriveSplitAnnotation (docs/real_data.md).
struct SplitAnnotationOptions {
  /// The rules that make episodes and events from visibility: the generator's defaults
  /// (docs/scenarios.md), so a split is annotated as the generator annotates its videos.
  EventAnnotationOptions events;
  /// bop_toolkit's visibility tolerance (calc_gt_info's delta, visib_mode "bop19"), metres: a
  /// rendered object pixel is visible unless the measured depth is closer by more than this.
  double visibility_delta_m = 0.015;
  /// Renderer threads; 0 = all hardware threads.
  int render_threads = 0;
  /// Called after each rendered image with (images rendered, images to render), serialised.
  std::function<void(int, int)> progress;
  /// Throws InputError naming `source` for a bad value.
  void Check(const std::string& source = "") const;
};

/// Derives what rrbench's tracking protocol needs of a plain BOP dataset and writes it into
/// `annotation_dir` in the benchmark layout (the same file formats, docs/episode_format.md):
///
/// - per scene, scene_gt_info.json: read from the scene when it has one; otherwise rendered from
///   the ground-truth poses and the models with the Embree renderer (every instance of the image
///   occluding the others) and checked against the measured depth as bop_toolkit's calc_gt_info
///   does (a pixel is occluded where the depth image is closer by more than visibility_delta_m,
///   so occluders without ground truth count when the depth sees them). rrbench's
///   px_count_in_image (out of view against occluded) is rendered when the file lacks it.
/// - per scene, episodes.json: AnnotateScene with `options.events`, the generator's rules.
/// - per episode, its first image's visible mask: copied from mask_visib/ when there, else
///   rendered as above.
/// - benchmark.json: one family per split, objects named obj_NNNNNN, and a `derived` record
///   (source folder, rules, what was read and what rendered per scene) so that a run is
///   reproducible from the files beside the results.
///
/// Deterministic: the same dataset and options give the same bytes. Throws InputError for bad
/// input (naming file and field); files are written atomically.
BenchmarkInfo DeriveSplitAnnotation(const BopSplitLayout& layout, const std::filesystem::path& annotation_dir,
                                    const SplitAnnotationOptions& options = {});

/// `bench` as track and eval read it: a folder with benchmark.json as it is; anything else as a
/// plain BOP dataset or split (FindBopSplits), derived into `derived_dir`.
BenchmarkSource OpenBenchmark(const std::filesystem::path& bench, const std::filesystem::path& derived_dir,
                              const SplitAnnotationOptions& options = {});

}  // namespace rrbench
