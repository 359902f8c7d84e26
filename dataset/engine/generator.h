#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dataset/bop/bop_scene.h"
#include "dataset/render/embree_scene.h"
#include "dataset/core/intrinsics.h"
#include "dataset/render/material.h"
#include "dataset/core/mesh.h"
#include "dataset/render/renderer.h"
#include "dataset/core/rigid3.h"
#include "dataset/render/sensor_model.h"

namespace rrbench {

/// One placed mesh of a generated scene.
struct SceneObject {
  int mesh = 0;     ///< index into SceneDescription::meshes
  int obj_id = 0;   ///< > 0: a ground-truth object (scene_gt entry, masks); <= 0: background
  Material material;
  /// world_from_obj per frame (metres), or a single pose for a static object.
  std::vector<Rigid3d> world_from_obj;
};

/// Everything that determines the bytes of a generated scene folder.
struct SceneDescription {
  std::vector<Mesh> meshes;
  std::vector<std::string> mesh_names;  ///< one per mesh, used in error messages
  std::vector<SceneObject> objects;
  Intrinsics intrinsics;
  std::vector<Rigid3d> world_from_cam;  ///< one per frame; its length is the frame count
  double frame_rate_hz = 30.0;          ///< frame i is at time i / frame_rate_hz seconds
  /// Lights with `direction_in_cam` read as the direction in the world frame; converted to
  /// the camera frame of each frame.
  Lighting lighting_in_world;
  bool shadows = true;
  SensorModel sensor;
  uint64_t seed = 0;
  double depth_scale = 1.0;             ///< depth image value * depth_scale = millimetres
  DepthFormat depth_format = DepthFormat::kPng16;
  int first_image_id = 0;               ///< image id of frame 0
  double visibility_delta_m = 0.015;    ///< bop_toolkit's delta for px_count_visib

  /// Throws InputError for: no frames, a bad mesh (no triangles, non-finite vertices), a mesh
  /// index out of range, a pose count that is neither 1 nor the frame count, bad intrinsics
  /// (e.g. zero focal length), a non-positive frame rate or depth scale, bad sensor parameters.
  void Check() const;
  int frame_count() const { return static_cast<int>(world_from_cam.size()); }
};

/// Options of a generator run (they never change the output bytes).
struct GeneratorOptions {
  int render_threads = 0;   ///< renderer worker threads, 0 = all
  int queue_capacity = 3;   ///< frames rendered ahead of the writer thread
  /// Stop (cleanly, as an interrupted run would, without the scene JSON files) after this many
  /// newly rendered frames; -1 = no limit. For tests and for splitting long runs.
  int max_new_frames = -1;
  /// Called after each frame is rendered or found complete (from the rendering thread), for
  /// progress reports.
  std::function<void()> on_frame;
};

/// What a generator run did.
struct GeneratorReport {
  int frames_rendered = 0;
  int frames_skipped = 0;  ///< complete from an earlier run with the same description
  bool complete = false;   ///< every frame is on disk and the scene JSON files are written
  double seconds = 0.0;
  int64_t ray_count = 0;
};

/// Renders every frame of `description` and writes the BOP scene folder `scene_dir`: rgb/,
/// depth/, mask/, mask_visib/ (gt index = order of the objects with obj_id > 0),
/// scene_camera.json (cam_K, depth_scale, cam_R_w2c, cam_t_w2c), scene_gt.json,
/// scene_gt_info.json, and .rrbench_frames/NNNNNN.json (per-frame completion records with the
/// description's signature).
///
/// Rendering and writing overlap (a writer thread behind a bounded queue). Every file is
/// written atomically; a frame counts as complete when its record exists, which is written
/// after its images. A rerun skips complete frames whose record carries the same signature,
/// so an interrupted run, resumed, gives the same bytes as an uninterrupted one; the same
/// description (including the seed) gives the same bytes. Noise of frame i draws from
/// DeriveSeed(seed, image id), so no frame depends on another.
GeneratorReport GenerateScene(const SceneDescription& description,
                              const std::filesystem::path& scene_dir,
                              const GeneratorOptions& options = {});

/// The version of the frame records that resuming trusts: part of every frame's signature, bumped
/// whenever the same description renders to other bytes. tests/data/generator_golden.json keeps
/// it beside the digest of a tiny fixed scene's bytes, and generator_test fails when the bytes
/// change while this stays the same.
int GeneratorRecordVersion();

/// world_from_obj (or world_from_cam) at time `t` seconds for per-frame `poses` at
/// `frame_rate_hz`: linear in translation, spherical-linear in rotation between the two
/// nearest frames, held constant before the first and after the last.
Rigid3d InterpolatePose(const std::vector<Rigid3d>& poses, double frame_rate_hz, double t);

}  // namespace rrbench
