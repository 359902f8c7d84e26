#include "tracker/detect/template_bank.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "tracker/core/mask_statistics.h"
#include "tracker/synthetic_scene.h"

namespace rrbench {
namespace {

using testing::TestAsset;
using testing::TestScene;
using testing::TestView;

const TestAsset& TexturedBox() {
  static const TestAsset asset = [] {
    for (TestAsset& a : testing::ProceduralAssets()) {
      if (a.name == "textured_box") return a;
    }
    throw std::logic_error("no textured_box asset");
  }();
  return asset;
}

SensorModel Tof() {
  SensorModel sensor;
  sensor.kind = SensorModel::Kind::kTof;
  return sensor;
}

/// Rotation error modulo the four proper symmetries of a box with three different sides
/// (the identity and the half turns about its axes), radians.
double BoxRotationError(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  double best = RotationAngle(estimate, truth);
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Matrix3d flip = AxisAngleRotation(Eigen::Vector3d::Unit(axis), M_PI);
    best = std::min(best, RotationAngle(estimate, truth * flip));
  }
  return best;
}

/// The pose of an object seen at `pixel`, `range` metres along its ray, that looks like
/// `centred_rotation` seen on the optical axis.
Rigid3d PoseAtPixel(const Intrinsics& k, const Eigen::Vector2d& pixel, double range,
                    const Eigen::Matrix3d& centred_rotation) {
  const Eigen::Matrix3d compensation = ViewpointCompensation(k, pixel);
  return Rigid3d(compensation * centred_rotation, range * k.BackProject(pixel, 1.0).normalized());
}

Descriptor ObservedDescriptor(const TestView& view, const TemplateBankOptions& options) {
  return ComputeDescriptor(view.visible_mask, view.frame.depth, view.frame.intrinsics, options);
}

const TemplateBank& BoxBank() {
  static const TemplateBank bank =
      TemplateBank::BuildOffline(TexturedBox().mesh, testing::TestIntrinsics(320, 240, 300.0), {});
  return bank;
}

/// A generic rotation (no face seen frontally).
Eigen::Matrix3d GenericRotation() {
  return AxisAngleRotation(Eigen::Vector3d(0.3, -0.8, 0.5).normalized(), 0.9);
}

TEST_CASE("TemplateBankOptions reject unknown keys and bad values", "[template_bank]") {
  TemplateBankOptions defaults;
  CHECK_NOTHROW(defaults.Check());
  CHECK(TemplateBankOptions::FromJson(defaults.ToJson(), "round trip").ToJson() == defaults.ToJson());
  const TemplateBankOptions changed =
      TemplateBankOptions::FromJson({{"crop_size", 48}, {"online_capacity", 8}}, "config.json");
  CHECK(changed.crop_size == 48);
  CHECK(changed.online_capacity == 8);
  CHECK(changed.offline_inplane_steps == defaults.offline_inplane_steps);

  CHECK_THROWS_WITH(TemplateBankOptions::FromJson({{"crop_sise", 32}}, "config.json"),
                    Catch::Contains("crop_sise"));
  CHECK_THROWS_AS(TemplateBankOptions::FromJson(nlohmann::json::array(), "config.json"), InputError);
  CHECK_THROWS_AS(TemplateBankOptions::FromJson({{"crop_size", "32"}}, "config.json"), InputError);
  const std::vector<std::pair<std::string, nlohmann::json>> bad = {
      {"crop_size", 30},           {"crop_size", 0},
      {"crop_padding", -0.1},      {"relief_weight", -1.0},
      {"offline_n_divides", 5},    {"offline_n_divides", -1},
      {"offline_inplane_steps", 0}, {"template_size", 16},
      {"online_capacity", 0},      {"online_min_rotation_gap", 4.0}};
  for (const auto& [key, value] : bad) {
    INFO(key << " = " << value);
    CHECK_THROWS_WITH(TemplateBankOptions::FromJson({{key, value}}, "config.json"),
                      Catch::Contains("config.json") && Catch::Contains(key));
  }
  CHECK_THROWS_AS(TemplateBankOptions::FromJson({{"silhouette_weight", 0.0},
                                                 {"contour_weight", 0.0},
                                                 {"relief_weight", 0.0},
                                                 {"normal_weight", 0.0}},
                                                "config.json"),
                  InputError);
}

TEST_CASE("Descriptors are unit, deterministic, empty for an empty mask", "[template_bank]") {
  const Intrinsics k = testing::TestIntrinsics(320, 240, 300.0);
  TestScene scene(TexturedBox());
  const TestView view = scene.Render(Rigid3d(GenericRotation(), {0.02, -0.01, 0.5}), k, Tof(), 3);
  const TemplateBankOptions options;
  const Descriptor descriptor = ObservedDescriptor(view, options);
  REQUIRE(descriptor.size() == DescriptorSize(options));
  CHECK(descriptor.norm() == Approx(1.0).epsilon(1e-5));
  CHECK(descriptor.allFinite());
  CHECK(ObservedDescriptor(view, options) == descriptor);
  // Without depth: still unit, the depth blocks zero, and different.
  const Descriptor silhouette_only = ComputeDescriptor(view.visible_mask, cv::Mat(), k, options);
  CHECK(silhouette_only.norm() == Approx(1.0).epsilon(1e-5));
  CHECK(silhouette_only.tail(64 + 144).isZero());
  CHECK_FALSE(descriptor.tail(64 + 144).isZero());
  // An empty mask.
  CHECK(ComputeDescriptor(cv::Mat::zeros(240, 320, CV_8U), view.frame.depth, k, options).size() == 0);
  // Wrong image types or sizes are precondition failures.
  CHECK_THROWS_AS(ComputeDescriptor(cv::Mat::zeros(100, 100, CV_8U), cv::Mat(), k, options),
                  std::invalid_argument);
  cv::Mat depth_64;
  view.frame.depth.convertTo(depth_64, CV_64F);
  CHECK_THROWS_AS(ComputeDescriptor(view.visible_mask, depth_64, k, options), std::invalid_argument);
}

TEST_CASE("Descriptors are invariant to the object's place in the image and its distance",
          "[template_bank]") {
  const Intrinsics k = testing::TestIntrinsics(320, 240, 300.0);
  TestScene scene(TexturedBox());
  const TemplateBankOptions options;
  Rng rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Matrix3d rotation = rng.UniformRotation();
    const Descriptor centred =
        ObservedDescriptor(scene.Render(PoseAtPixel(k, {k.cx, k.cy}, 0.5, rotation), k, Tof(), 1), options);
    // Shifted by up to 19 degrees off the axis, with the view kept (viewpoint-compensated).
    const Eigen::Vector2d pixel(k.cx + (trial % 2 ? 90.0 : -85.0), k.cy + (trial / 2 ? 50.0 : -45.0));
    const Descriptor shifted =
        ObservedDescriptor(scene.Render(PoseAtPixel(k, pixel, 0.5, rotation), k, Tof(), 2), options);
    // Twice as far: half the size in the image.
    const Descriptor far =
        ObservedDescriptor(scene.Render(PoseAtPixel(k, {k.cx, k.cy}, 1.0, rotation), k, Tof(), 3), options);
    CHECK(centred.dot(shifted) > 0.95);
    CHECK(centred.dot(far) > 0.95);
  }
}

TEST_CASE("Descriptors tell clearly different views of a box apart", "[template_bank]") {
  const Intrinsics k = testing::TestIntrinsics(320, 240, 300.0);
  TestScene scene(TexturedBox());
  const TemplateBankOptions options;
  // The box (0.09 x 0.06 x 0.12) seen tilted 25 degrees from its largest face, and from its
  // smallest face turned 90 degrees away: both silhouettes are near-rectangles.
  const Eigen::Matrix3d tilt = AxisAngleRotation(Eigen::Vector3d(1, 1, 0).normalized(), 0.45);
  const Eigen::Matrix3d face_large = tilt * AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI / 2);
  const Eigen::Matrix3d face_small = tilt * AxisAngleRotation(Eigen::Vector3d::UnitY(), M_PI / 2);
  const Descriptor a = ObservedDescriptor(scene.Render(Rigid3d(face_large, {0, 0, 0.5}), k, Tof(), 1), options);
  const Descriptor a_again =
      ObservedDescriptor(scene.Render(Rigid3d(face_large, {0.03, 0.02, 0.55}), k, Tof(), 2), options);
  const Descriptor b = ObservedDescriptor(scene.Render(Rigid3d(face_small, {0, 0, 0.5}), k, Tof(), 3), options);
  INFO("same view " << a.dot(a_again) << ", other view " << a.dot(b));
  CHECK(a.dot(a_again) > 0.95);
  CHECK(a.dot(b) < 0.8);
  CHECK(a.dot(b) < a.dot(a_again) - 0.15);
}

TEST_CASE("The offline bank covers the sphere and each template retrieves its own view",
          "[template_bank]") {
  const TemplateBank& bank = BoxBank();
  const TemplateBankOptions& options = bank.options();
  REQUIRE(bank.size() == 162u * 12u);
  CHECK(bank.is_offline());
  CHECK(bank.center_in_obj().norm() < 1e-9);
  CHECK_THROWS_AS(TemplateBank(bank).AddAnchor(bank.descriptor(0), Eigen::Matrix3d::Identity()),
                  std::logic_error);
  for (size_t i = 0; i < bank.size(); ++i) {
    REQUIRE(IsRotation(bank.rotation(static_cast<int>(i)), 1e-9));
    REQUIRE(bank.descriptor(static_cast<int>(i)).norm() == Approx(1.0).epsilon(1e-5));
  }
  // In-plane copies: entry d * 12 + s is entry d * 12 turned by s * 30 degrees about z.
  const Eigen::Matrix3d turn = AxisAngleRotation(Eigen::Vector3d::UnitZ(), 5 * M_PI / 6);
  CHECK(bank.rotation(7 * 12 + 5).isApprox(turn * bank.rotation(7 * 12), 1e-9));

  // A perfect render of the mesh alone, on the axis of another camera at another distance,
  // at an entry's rotation: retrieves that entry's view (or a symmetric copy) top-1. This
  // checks the rotated in-plane copies against direct renders.
  const Intrinsics k = testing::TestIntrinsics(320, 240, 300.0);
  EmbreeSceneOptions scene_options;
  scene_options.thread_count = 1;
  EmbreeScene scene(scene_options);
  const int mesh = scene.AddMesh(TexturedBox().mesh, "box");
  RendererOptions renderer_options;
  renderer_options.thread_count = 1;
  const Renderer renderer(scene, renderer_options);
  Rng rng(5);
  int retrieved = 0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    const int index = static_cast<int>(rng.UniformInt(0, static_cast<int64_t>(bank.size()) - 1));
    const cv::Mat depth = renderer.RenderObjectDepth(mesh, Rigid3d(bank.rotation(index), {0, 0, 0.6}), k);
    cv::Mat mask;
    cv::compare(depth, 0.0, mask, cv::CMP_GT);
    const Descriptor query = ComputeDescriptor(mask, depth, k, options);
    INFO("entry " << index << ", in-plane step " << index % options.offline_inplane_steps);
    CHECK(query.dot(bank.descriptor(index)) > 0.95);
    const std::vector<TemplateMatch> top = bank.TopK(query, 1);
    REQUIRE(top.size() == 1);
    retrieved += BoxRotationError(top[0].rotation, bank.rotation(index)) < 2.0 * M_PI / 180.0;
  }
  CHECK(retrieved >= trials - 2);
}

TEST_CASE("Offline retrieval with viewpoint compensation finds tof-sensor views of a box",
          "[template_bank]") {
  const TemplateBank& bank = BoxBank();
  const Intrinsics k = testing::TestIntrinsics(320, 240, 300.0);
  TestScene scene(TexturedBox());
  Rng rng(2024);
  const int trials = 30;
  int found = 0, strict = 0, strict_uncompensated = 0;
  for (int trial = 0; trial < trials; ++trial) {
    // Random rotation, 0.45 to 0.6 m away, up to 19 degrees off the optical axis.
    const Eigen::Vector2d pixel(k.cx + rng.Uniform(-90.0, 90.0), k.cy + rng.Uniform(-50.0, 50.0));
    const Rigid3d cam_from_obj(rng.UniformRotation(), k.BackProject(pixel, rng.Uniform(0.45, 0.6)));
    const TestView view = scene.Render(cam_from_obj, k, Tof(), 100 + trial);
    const Descriptor query = ObservedDescriptor(view, bank.options());
    const Eigen::Matrix3d compensation = ViewpointCompensation(k, MaskBoxCentre(view.visible_mask));
    double best = M_PI, best_uncompensated = M_PI;
    for (const TemplateMatch& match : bank.TopK(query, 5)) {
      best = std::min(best, BoxRotationError(compensation * match.rotation, cam_from_obj.rotation));
      best_uncompensated = std::min(best_uncompensated, BoxRotationError(match.rotation, cam_from_obj.rotation));
    }
    found += best < 30.0 * M_PI / 180.0;
    strict += best < 15.0 * M_PI / 180.0;
    strict_uncompensated += best_uncompensated < 15.0 * M_PI / 180.0;
  }
  INFO(found << " of " << trials << " within 30 degrees; within 15 degrees " << strict
              << ", without compensation " << strict_uncompensated);
  CHECK(found >= 24);
  // Compensation turns the right way: it brings more candidates close than it takes away.
  CHECK(strict >= strict_uncompensated + 3);
}

TEST_CASE("TopK sorts by similarity, ties by index", "[template_bank]") {
  TemplateBankOptions options;
  options.online_min_rotation_gap = 0.0;
  TemplateBank bank(options);
  const int n = DescriptorSize(options);
  CHECK(bank.TopK(Descriptor::Ones(n).normalized(), 3).empty());
  // Anchors 0 and 2 equal, 1 nearer the query, 3 opposite.
  Descriptor query = Descriptor::Zero(n);
  query[0] = 1.0f;
  Descriptor near = Descriptor::Zero(n), equal = Descriptor::Zero(n), opposite = -query;
  near[0] = 0.9f, near[1] = std::sqrt(1.0f - 0.81f);
  equal[0] = 0.5f, equal[1] = std::sqrt(0.75f);
  for (const Descriptor& d : {equal, near, equal, opposite}) {
    bank.AddAnchor(d, AxisAngleRotation(Eigen::Vector3d::UnitZ(), 0.3 * bank.size()));
  }
  REQUIRE(bank.size() == 4);
  const std::vector<TemplateMatch> all = bank.TopK(query, 10);
  REQUIRE(all.size() == 4);
  CHECK(all[0].index == 1);
  CHECK(all[1].index == 0);
  CHECK(all[2].index == 2);
  CHECK(all[3].index == 3);
  CHECK(all[0].similarity == Approx(0.9).epsilon(1e-6));
  CHECK(all[3].similarity == Approx(-1.0).epsilon(1e-6));
  CHECK(all[1].rotation.isApprox(bank.rotation(0)));
  CHECK(bank.TopK(query, 2).size() == 2);
  CHECK(bank.TopK(query, 0).empty());
  CHECK(bank.TopK(Descriptor(), 3).empty());
  CHECK_THROWS_AS(bank.TopK(Descriptor::Ones(n + 1), 3), std::invalid_argument);
}

TEST_CASE("Online anchors: retrieved first, replaced when near, oldest dropped when full",
          "[template_bank]") {
  TemplateBankOptions options;
  options.online_capacity = 4;
  options.online_min_rotation_gap = 10.0 * M_PI / 180.0;
  TemplateBank bank(options);
  const int n = DescriptorSize(options);
  Rng rng(3);
  auto random_descriptor = [&] {
    Descriptor d(n);
    for (int i = 0; i < n; ++i) d[i] = static_cast<float>(rng.Normal());
    return Descriptor(d.normalized());
  };
  auto about_z = [](double degrees) {
    return AxisAngleRotation(Eigen::Vector3d::UnitZ(), degrees * M_PI / 180.0);
  };
  std::vector<Descriptor> descriptors;
  for (int i = 0; i < 4; ++i) {
    descriptors.push_back(random_descriptor());
    bank.AddAnchor(descriptors.back(), about_z(40.0 * i));
    REQUIRE(bank.size() == static_cast<size_t>(i + 1));
    // Retrieved first for its own descriptor.
    const std::vector<TemplateMatch> top = bank.TopK(descriptors.back(), 1);
    REQUIRE(top.size() == 1);
    CHECK(top[0].index == i);
    CHECK(top[0].similarity == Approx(1.0).epsilon(1e-5));
    CHECK(top[0].rotation.isApprox(about_z(40.0 * i)));
  }
  // Within the gap of anchor 1 (40 degrees): replaces it in place; size unchanged.
  const Descriptor replacement = random_descriptor();
  bank.AddAnchor(replacement, about_z(45.0));
  CHECK(bank.size() == 4);
  CHECK(bank.rotation(1).isApprox(about_z(45.0)));
  CHECK(bank.TopK(replacement, 1)[0].index == 1);
  CHECK(bank.TopK(descriptors[1], 1)[0].similarity < 0.5);
  // Full, and far from all: the oldest (anchor 0) goes, then anchor 2 (1 was refreshed).
  bank.AddAnchor(random_descriptor(), about_z(200.0));
  CHECK(bank.size() == 4);
  CHECK(bank.rotation(0).isApprox(about_z(200.0)));
  bank.AddAnchor(random_descriptor(), about_z(250.0));
  CHECK(bank.rotation(2).isApprox(about_z(250.0)));
  CHECK(bank.rotation(1).isApprox(about_z(45.0)));
  CHECK(bank.rotation(3).isApprox(about_z(120.0)));
  // Preconditions.
  CHECK_THROWS_AS(bank.AddAnchor(Descriptor(), about_z(0.0)), std::invalid_argument);
  CHECK_THROWS_AS(bank.AddAnchor(Descriptor::Ones(n + 1), about_z(0.0)), std::invalid_argument);
  CHECK_THROWS_AS(bank.AddAnchor(random_descriptor(), 2.0 * Eigen::Matrix3d::Identity()),
                  std::invalid_argument);
}

}  // namespace
}  // namespace rrbench
