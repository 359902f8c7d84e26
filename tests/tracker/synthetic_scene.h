#pragma once

// Rendered test frames of procedural assets in front of a background plane, for the tracker
// tests: the object is obj_id 1, the plane occludes nothing and gives depth and colour behind it.

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/render/embree_scene.h"
#include "dataset/core/frame.h"
#include "dataset/render/material.h"
#include "dataset/core/model_info.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/core/random.h"
#include "dataset/render/renderer.h"
#include "dataset/render/sensor_model.h"

namespace rrbench::testing {

/// A procedural asset with how it looks and how it is judged.
struct TestAsset {
  std::string name;
  Mesh mesh;
  ModelInfo info;
  Material material;
  enum class Symmetry { kNone, kAxisZ, kFull } symmetry = Symmetry::kNone;
};

inline std::vector<TestAsset> ProceduralAssets() {
  std::vector<TestAsset> assets;
  auto add = [&](const std::string& name, Mesh mesh, Material material, TestAsset::Symmetry symmetry) {
    TestAsset asset;
    asset.name = name;
    asset.info = ComputeModelInfo(mesh);
    if (symmetry == TestAsset::Symmetry::kAxisZ) asset.info.symmetries_continuous.push_back({});
    asset.mesh = std::move(mesh);
    asset.material = material;
    asset.symmetry = symmetry;
    assets.push_back(std::move(asset));
  };
  Material red;
  red.albedo = {0.8, 0.15, 0.1};
  add("box", MakeBox({0.10, 0.07, 0.05}), red, TestAsset::Symmetry::kNone);
  Material green;
  green.albedo = {0.15, 0.7, 0.2};
  add("cylinder", MakeCylinder(0.035, 0.10, 48), green, TestAsset::Symmetry::kAxisZ);
  Material blue;
  blue.albedo = {0.1, 0.25, 0.85};
  add("sphere", MakeUvSphere(0.045, 32, 16), blue, TestAsset::Symmetry::kFull);
  Material checker;
  checker.procedural.kind = ProceduralTexture::Kind::kChecker;
  checker.procedural.color_a = {0.95, 0.6, 0.1};
  checker.procedural.color_b = {0.1, 0.1, 0.5};
  checker.procedural.period = 0.02;
  add("textured_box", MakeBox({0.09, 0.06, 0.12}), checker, TestAsset::Symmetry::kNone);
  return assets;
}

/// One rendered frame with its ground truth.
struct TestView {
  Frame frame;
  Rigid3d cam_from_obj;
  cv::Mat visible_mask;  // CV_8U
};

/// The asset and a background plane in an Embree scene, rendered at chosen poses.
class TestScene {
 public:
  explicit TestScene(const TestAsset& asset) : scene_(SceneOptions()), renderer_(scene_, RenderOptions1()) {
    const int mesh = scene_.AddMesh(asset.mesh, asset.name);
    object_ = scene_.AddInstance(mesh, 1, asset.material);
    const int plane_mesh = scene_.AddMesh(MakePlane(4.0, 4.0, 1), "plane");
    Material grey;
    grey.albedo = {0.5, 0.5, 0.48};
    grey.procedural.kind = ProceduralTexture::Kind::kStripes;
    grey.procedural.color_a = {0.55, 0.55, 0.52};
    grey.procedural.color_b = {0.42, 0.42, 0.4};
    grey.procedural.period = 0.08;
    grey.procedural.axis = 0;
    plane_ = scene_.AddInstance(plane_mesh, 0, grey);
  }

  /// Renders the object at `cam_from_obj` with the plane `plane_gap` metres behind its centre.
  TestView Render(const Rigid3d& cam_from_obj, const Intrinsics& intrinsics,
                  const SensorModel& sensor, uint64_t seed, double plane_gap = 0.25) {
    scene_.SetPose(object_, cam_from_obj);
    // The plane faces +z in its frame; turned about x it faces the camera.
    const Eigen::Matrix3d flip = AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI);
    scene_.SetPose(plane_, Rigid3d(flip, Eigen::Vector3d(0, 0, cam_from_obj.translation.z() + plane_gap)));
    scene_.Commit();
    RenderOptions options;
    const RenderOutput output = renderer_.Render(intrinsics, Lighting{}, options);
    TestView view;
    view.cam_from_obj = cam_from_obj;
    view.frame.intrinsics = intrinsics;
    view.frame.rgb = SimulateRgb(sensor.rgb, output.rgb, seed);
    view.frame.depth = SimulateDepth(sensor, output, intrinsics, seed);
    view.visible_mask = cv::Mat(intrinsics.height, intrinsics.width, CV_8U, cv::Scalar(0));
    for (const ObjectRender& object : output.objects) {
      if (object.obj_id == 1) view.visible_mask = object.mask_visib.clone();
    }
    return view;
  }

 private:
  static EmbreeSceneOptions SceneOptions() {
    EmbreeSceneOptions options;
    options.thread_count = 1;
    return options;
  }
  static RendererOptions RenderOptions1() {
    RendererOptions options;
    options.thread_count = 1;
    return options;
  }
  EmbreeScene scene_;
  Renderer renderer_;
  int object_ = 0;
  int plane_ = 0;
};

inline Intrinsics TestIntrinsics(int width = 320, int height = 240, double focal = 520.0) {
  Intrinsics k;
  k.fx = k.fy = focal;
  k.width = width;
  k.height = height;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

/// A random ground-truth pose: uniform rotation, 0.4 to 0.55 m away, near the optical axis.
inline Rigid3d RandomTestPose(Rng& rng) {
  const double z = rng.Uniform(0.4, 0.55);
  return Rigid3d(rng.UniformRotation(), Eigen::Vector3d(rng.Uniform(-0.03, 0.03), rng.Uniform(-0.02, 0.02), z));
}

/// `pose` perturbed by a rotation of up to `max_angle` radians about a random axis through the
/// object origin and a translation of up to `max_translation` metres in a random direction.
inline Rigid3d Perturb(const Rigid3d& pose, double max_angle, double max_translation, Rng& rng) {
  const Eigen::Matrix3d delta = AxisAngleRotation(rng.UnitVector(), rng.Uniform(0.0, max_angle));
  return Rigid3d(pose.rotation * delta, pose.translation + rng.Uniform(0.0, max_translation) * rng.UnitVector());
}

/// The camera's direction seen from the object: the camera centre in the object frame, unit.
inline Eigen::Vector3d ViewInObj(const Rigid3d& cam_from_obj) {
  return (-(cam_from_obj.rotation.transpose() * cam_from_obj.translation)).normalized();
}

/// IoU of two masks (non-zero = set) of the same size.
inline double MaskIou(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat both, either;
  cv::bitwise_and(a != 0, b != 0, both);
  cv::bitwise_or(a != 0, b != 0, either);
  const int union_area = cv::countNonZero(either);
  return union_area > 0 ? double(cv::countNonZero(both)) / union_area : 0.0;
}

}  // namespace rrbench::testing
