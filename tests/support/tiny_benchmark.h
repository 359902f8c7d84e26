#pragma once

#include <Eigen/Core>
#include <filesystem>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/render/embree_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/render/renderer.h"
#include "dataset/render/sensor_model.h"

namespace rrbench::testing {

/// A one-family benchmark ("tiny"): a red box turning and moving slowly in front of a wall,
/// `frames` rendered 160 x 120 frames with perfect depth, masks and scene_gt_info.json, and one
/// episode over all of them.
inline void WriteTinyBenchmark(const std::filesystem::path& bench, int frames = 6) {
  const Mesh box = MakeBox({0.10, 0.07, 0.05});
  WritePly(box, bench / "models" / "obj_000001.ply");
  WriteModelsInfo({{1, ComputeModelInfo(box)}}, bench / "models");
  EmbreeScene scene;
  Material red;
  red.albedo = {0.8, 0.15, 0.1};
  const int object = scene.AddInstance(scene.AddMesh(box, "box"), 1, red);
  const int wall = scene.AddInstance(scene.AddMesh(MakePlane(3, 3), "wall"), 0);
  scene.SetPose(wall, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI), {0, 0, 0.8}));
  Renderer renderer(scene);
  const Intrinsics camera =
      Intrinsics::FromK((Eigen::Matrix3d() << 300, 0, 79.5, 0, 300, 59.5, 0, 0, 1).finished(), 160, 120);
  const std::filesystem::path scene_dir = bench / "tiny" / "000001";
  BopScene bop;
  for (int image_id = 0; image_id < frames; ++image_id) {
    const Rigid3d pose(AxisAngleRotation(Eigen::Vector3d(1, 2, 3).normalized(), 0.6 + 0.02 * image_id),
                       Eigen::Vector3d(0.002 * image_id, 0.0, 0.5));
    scene.SetPose(object, pose);
    scene.Commit();
    const RenderOutput output = renderer.Render(camera, Lighting{});
    CameraInfo info;
    info.intrinsics = camera;
    bop.cameras[image_id] = info;
    GtPose gt;
    gt.obj_id = 1;
    gt.cam_from_obj = pose;
    bop.gt[image_id] = {gt};
    bop.gt_info[image_id] = {output.objects.at(0).info};
    WriteRgb(scene_dir, image_id, SimulateRgb(RgbParameters{}, output.rgb, 1));
    WriteDepth(scene_dir, image_id, output.depth, 1.0);
    WriteMask(scene_dir, image_id, 0, true, output.objects.at(0).mask_visib);
    WriteMask(scene_dir, image_id, 0, false, output.objects.at(0).mask);
  }
  WriteBopSceneJson(bop, scene_dir);
  SceneEpisodes episodes;
  episodes.episodes = {{0, 1, 0, 0, frames - 1}};
  WriteSceneEpisodes(episodes, scene_dir);
  BenchmarkInfo info;
  info.preset = "tiny";
  FamilyInfo family;
  family.name = "tiny";
  family.scene_ids = {1};
  family.obj_ids = {1};
  family.videos = 1;
  family.episodes = 1;
  info.families = {family};
  info.objects[1] = {"red_box", "tiny"};
  WriteBenchmarkInfo(info, bench);
}

}  // namespace rrbench::testing
