#include "dataset/engine/render_benchmark.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>

#include "dataset/render/embree_scene.h"
#include "dataset/core/input_error.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/core/statistics.h"
#include "dataset/render/renderer.h"

namespace rrbench {
namespace fs = std::filesystem;
void RenderBenchmarkOptions::Check() const {
  if (frames < 1) throw InputError("", "--frames", "expected at least 1 frame");
  if (repeats < 1) throw InputError("", "--repeats", "expected at least 1 repetition");
  if (threads < 0) throw InputError("", "--threads", "expected 0 (all) or a positive count");
  if (sensor != "perfect" && sensor != "tof" && sensor != "stereo") {
    throw InputError("", "--sensor", "unknown sensor '" + sensor + "'; known: perfect, tof, stereo");
  }
}

SceneDescription MakeRenderBenchmarkScene(int frames) {
  SceneDescription d;
  d.meshes = {MakeBox({0.12, 0.08, 0.06}), MakeUvSphere(0.05, 48, 24), MakeCylinder(0.035, 0.12, 48),
              MakePlane(3.0, 3.0, 8)};
  d.mesh_names = {"box", "sphere", "cylinder", "floor"};
  Material checker, stripes, label, floor;
  checker.procedural.kind = ProceduralTexture::Kind::kChecker;
  checker.procedural.color_a = {0.85, 0.3, 0.2};
  checker.procedural.color_b = {0.95, 0.9, 0.8};
  checker.procedural.period = 0.02;
  stripes.procedural.kind = ProceduralTexture::Kind::kStripes;
  stripes.procedural.color_a = {0.2, 0.4, 0.9};
  stripes.procedural.period = 0.015;
  stripes.specular = 0.5;
  label.albedo = {0.9, 0.8, 0.2};
  label.procedural.kind = ProceduralTexture::Kind::kLabel;
  label.procedural.label_height = 0.06;
  label.procedural.period = 0.008;
  floor.albedo = {0.5, 0.5, 0.5};
  floor.specular = 0.05;
  floor.procedural.kind = ProceduralTexture::Kind::kChecker;
  floor.procedural.color_a = {0.55, 0.55, 0.5};
  floor.procedural.color_b = {0.35, 0.35, 0.4};
  floor.procedural.period = 0.1;
  SceneObject box{0, 1, checker, {}}, sphere{1, 2, stripes, {}}, cylinder{2, 3, label, {}};
  SceneObject ground{3, 0, floor, {Rigid3d()}};
  for (int i = 0; i < frames; ++i) {
    const double t = i / 30.0;
    box.world_from_obj.emplace_back(AxisAngleRotation(Eigen::Vector3d::UnitZ(), 1.5 * t),
                                    Eigen::Vector3d(-0.15 + 0.05 * std::sin(t), 0.02, 0.03));
    sphere.world_from_obj.emplace_back(AxisAngleRotation(Eigen::Vector3d::UnitX(), t),
                                       Eigen::Vector3d(0.05 * std::cos(2 * t), -0.1, 0.05 + 0.03 * std::sin(3 * t)));
    cylinder.world_from_obj.emplace_back(AxisAngleRotation(Eigen::Vector3d::UnitY(), 0.3 * std::sin(t)),
                                         Eigen::Vector3d(0.14, 0.08, 0.06));
    // Camera 0.75 m from the scene centre, 50 degrees down, orbiting slowly.
    const double azimuth = -M_PI / 2 + 0.2 * t, elevation = 50.0 * M_PI / 180.0, radius = 0.75;
    const Eigen::Vector3d eye(radius * std::cos(elevation) * std::cos(azimuth),
                              radius * std::cos(elevation) * std::sin(azimuth), radius * std::sin(elevation));
    const Eigen::Vector3d forward = (-eye).normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d down = forward.cross(right);
    Eigen::Matrix3d world_from_cam_rotation;
    world_from_cam_rotation << right, down, forward;
    d.world_from_cam.emplace_back(world_from_cam_rotation, eye);
  }
  d.objects = {box, sphere, cylinder, ground};
  d.intrinsics.fx = d.intrinsics.fy = 525.0;
  d.intrinsics.cx = 319.5;
  d.intrinsics.cy = 239.5;
  d.intrinsics.width = 640;
  d.intrinsics.height = 480;
  d.lighting_in_world.lights = {DirectionalLight{{0.4, 0.3, -1.0}, {0.75, 0.75, 0.72}}};
  d.lighting_in_world.ambient = {0.25, 0.25, 0.27};
  d.lighting_in_world.background = {0.1, 0.1, 0.12};
  d.seed = 1;
  return d;
}

RenderBenchmarkResult RunRenderBenchmark(const RenderBenchmarkOptions& options) {
  options.Check();
  SceneDescription description = MakeRenderBenchmarkScene(options.frames);
  if (options.sensor == "tof") description.sensor.kind = SensorModel::Kind::kTof;
  if (options.sensor == "stereo") description.sensor.kind = SensorModel::Kind::kStereo;
  RenderBenchmarkResult result;
  result.width = description.intrinsics.width;
  result.height = description.intrinsics.height;
  result.objects = 3;
  result.frames = options.frames;
  result.repeats = options.repeats;
  const bool temporary = options.output_dir.empty();
  const fs::path root = temporary ? fs::temp_directory_path() /
                                        ("rrbench_bench_render_" + std::to_string(::getpid()))
                                  : options.output_dir;
  std::vector<double> mrays_runs;
  GeneratorOptions generator_options;
  generator_options.render_threads = options.threads;
  if (!options.rays_only) {
    for (int repeat = 0; repeat < options.repeats; ++repeat) {
      const fs::path scene_dir = root / "000000";
      fs::remove_all(scene_dir);  // a fresh folder, so nothing is resumed
      const GeneratorReport report = GenerateScene(description, scene_dir, generator_options);
      result.frames_per_s_runs.push_back(report.frames_rendered / report.seconds);
      mrays_runs.push_back(report.ray_count / report.seconds * 1e-6);
    }
  }
  // The ray-casting limit on the same scene and poses.
  EmbreeSceneOptions scene_options;
  scene_options.thread_count = options.threads;
  EmbreeScene scene(scene_options);
  for (size_t i = 0; i < description.meshes.size(); ++i) {
    scene.AddMesh(description.meshes[i], description.mesh_names[i]);
  }
  for (const SceneObject& object : description.objects) {
    scene.AddInstance(object.mesh, object.obj_id, object.material);
  }
  RendererOptions renderer_options;
  renderer_options.thread_count = options.threads;
  const Renderer renderer(scene, renderer_options);
  result.threads = renderer.thread_count();
  for (int repeat = 0; repeat < options.repeats; ++repeat) {
    double seconds = 0.0;
    int64_t rays = 0;
    for (int frame = 0; frame < options.frames; ++frame) {
      const Rigid3d cam_from_world = description.world_from_cam[frame].Inverse();
      for (size_t i = 0; i < description.objects.size(); ++i) {
        const auto& poses = description.objects[i].world_from_obj;
        scene.SetPose(static_cast<int>(i), cam_from_world * poses[poses.size() == 1 ? 0 : frame]);
      }
      scene.Commit();
      const auto start = std::chrono::steady_clock::now();
      rays += renderer.CastPrimaryRays(description.intrinsics);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    result.rays_only_mrays_per_s_runs.push_back(rays / seconds * 1e-6);
  }
  if (temporary) {
    std::error_code error;
    fs::remove_all(root, error);
  }
  result.frames_per_s = Median(result.frames_per_s_runs, 0.0);
  result.mrays_per_s = Median(mrays_runs, 0.0);
  result.rays_only_mrays_per_s = Median(result.rays_only_mrays_per_s_runs, 0.0);
  return result;
}

}  // namespace rrbench
