#include "dataset/render/sensor_model.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/render/embree_scene.h"
#include "dataset/core/input_error.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/render/renderer.h"

namespace rrbench {
namespace {

Intrinsics Camera() {
  Intrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = 300.0;
  intrinsics.cx = 159.5;
  intrinsics.cy = 119.5;
  intrinsics.width = 320;
  intrinsics.height = 240;
  return intrinsics;
}

/// A large plane at distance `z` whose normal is tilted by `tilt` radians about the camera's
/// y axis, rendered with ambient light only so that its colour is its albedo.
RenderOutput RenderPlane(double z, double tilt, const Material& material = {}) {
  EmbreeScene scene;
  const int plane = scene.AddInstance(scene.AddMesh(MakePlane(40.0, 40.0), "plane"), 1, material);
  const Eigen::Matrix3d facing = AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI);
  scene.SetPose(plane, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitY(), tilt) * facing, {0, 0, z}));
  scene.Commit();
  Lighting lighting;
  lighting.lights.clear();
  lighting.ambient = {1, 1, 1};
  RenderOptions options;
  options.object_masks = false;
  return Renderer(scene).Render(Camera(), lighting, options);
}

struct ErrorStats {
  double mean = 0, stddev = 0, dropout = 0;
  int count = 0;
};

/// Statistics of measured - true depth over the pixels where `include` holds (and the render
/// has depth), ignoring a 3-pixel border.
template <typename Include>
ErrorStats Measure(const cv::Mat& measured, const cv::Mat& truth, const Include& include) {
  double sum = 0, sum_square = 0;
  int valid = 0, total = 0;
  for (int row = 3; row < truth.rows - 3; ++row) {
    for (int column = 3; column < truth.cols - 3; ++column) {
      const float z = truth.at<float>(row, column);
      if (!(z > 0) || !include(row, column)) continue;
      ++total;
      const float m = measured.at<float>(row, column);
      if (!(m > 0)) continue;
      ++valid;
      sum += m - z;
      sum_square += (m - z) * (m - z);
    }
  }
  ErrorStats stats;
  stats.count = total;
  stats.mean = sum / valid;
  stats.stddev = std::sqrt(sum_square / valid - stats.mean * stats.mean);
  stats.dropout = 1.0 - static_cast<double>(valid) / total;
  return stats;
}

TEST_CASE("ToF depth error on a plane matches the axial model and its dropout", "[sensor]") {
  SensorModel sensor;
  sensor.kind = SensorModel::Kind::kTof;
  sensor.tof.random_dropout_probability = 0.02;
  const TofParameters& p = sensor.tof;
  for (double z : {0.6, 1.5, 3.0}) {
    INFO("z = " << z);
    const RenderOutput render = RenderPlane(z, 0.0);
    const cv::Mat measured = SimulateDepth(sensor, render, Camera(), 101);
    const ErrorStats stats = Measure(measured, render.depth, [](int, int) { return true; });
    const double sigma = p.axial_sigma_base + p.axial_sigma_quadratic * (z - p.axial_reference) * (z - p.axial_reference);
    // Rounding to the quantisation step adds step^2 / 12 of variance (Sheppard).
    const double expected = std::sqrt(sigma * sigma + p.quantization * p.quantization / 12.0);
    CHECK(std::abs(stats.stddev - expected) / expected < 0.10);
    CHECK(std::abs(stats.mean) < 0.10 * expected);
    CHECK(std::abs(stats.dropout - p.random_dropout_probability) / p.random_dropout_probability < 0.10);
  }
}

TEST_CASE("ToF drops pixels at grazing angles and at object boundaries", "[sensor]") {
  SensorModel sensor;
  sensor.kind = SensorModel::Kind::kTof;
  const TofParameters& p = sensor.tof;
  const RenderOutput render = RenderPlane(1.0, 78.0 * M_PI / 180.0);
  const cv::Mat measured = SimulateDepth(sensor, render, Camera(), 102);
  const double grazing_cos = std::cos(p.grazing_angle_deg * M_PI / 180.0);
  auto grazing = [&](int row, int column) { return render.incidence_cos.at<float>(row, column) < grazing_cos; };
  const ErrorStats stats = Measure(measured, render.depth, grazing);
  REQUIRE(stats.count > 1000);
  const double expected = 1.0 - (1.0 - p.grazing_dropout_probability) * (1.0 - p.random_dropout_probability);
  CHECK(std::abs(stats.dropout - expected) / expected < 0.10);

  // A box in front of a wall: its outline pixels are edges.
  EmbreeScene scene;
  const int box = scene.AddInstance(scene.AddMesh(MakeBox({0.3, 0.3, 0.3}), "box"), 1);
  const int wall = scene.AddInstance(scene.AddMesh(MakePlane(10, 10), "wall"), 0);
  scene.SetPose(box, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 1.0}));
  scene.SetPose(wall, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI), {0, 0, 2.0}));
  scene.Commit();
  const RenderOutput edges = Renderer(scene).Render(Camera(), Lighting{});
  const cv::Mat edge_measured = SimulateDepth(sensor, edges, Camera(), 103);
  int edge_pixels = 0, dropped = 0, flying = 0;
  const cv::Mat& depth = edges.depth;
  for (int row = 1; row < depth.rows - 1; ++row) {
    for (int column = 1; column < depth.cols - 1; ++column) {
      const float z = depth.at<float>(row, column);
      const bool edge = std::abs(depth.at<float>(row, column + 1) - z) > p.edge_threshold ||
                        std::abs(depth.at<float>(row, column - 1) - z) > p.edge_threshold ||
                        std::abs(depth.at<float>(row + 1, column) - z) > p.edge_threshold ||
                        std::abs(depth.at<float>(row - 1, column) - z) > p.edge_threshold;
      if (!edge) continue;
      ++edge_pixels;
      const float m = edge_measured.at<float>(row, column);
      if (m == 0) ++dropped;
      if (m > 1.2 && m < 1.8) ++flying;  // between the box front (0.85 m) and the wall (2 m)
    }
  }
  REQUIRE(edge_pixels > 300);
  const double expected_dropout = p.edge_dropout_probability + (1 - p.edge_dropout_probability) * p.random_dropout_probability;
  CHECK(std::abs(static_cast<double>(dropped) / edge_pixels - expected_dropout) / expected_dropout < 0.25);
  CHECK(flying > 0);
}

TEST_CASE("Stereo depth error on a textured plane follows the disparity model", "[sensor]") {
  SensorModel sensor;
  sensor.kind = SensorModel::Kind::kStereo;
  const StereoParameters& p = sensor.stereo;
  Material checker;
  checker.procedural.kind = ProceduralTexture::Kind::kChecker;
  checker.procedural.period = 0.008;
  for (double z : {0.8, 1.5, 2.5}) {
    INFO("z = " << z);
    const RenderOutput render = RenderPlane(z, 0.0, checker);
    const cv::Mat measured = SimulateDepth(sensor, render, Camera(), 201);
    // Only where the right camera sees the plane too: the first d columns fall outside it.
    const double focal_baseline = Camera().fx * p.baseline;
    const int first_column = static_cast<int>(std::ceil(focal_baseline / z)) + 1;
    const ErrorStats stats = Measure(measured, render.depth,
                                     [&](int, int column) { return column >= first_column; });
    const double disparity_sigma = std::sqrt(p.disparity_sigma_px * p.disparity_sigma_px +
                                             p.subpixel_step_px * p.subpixel_step_px / 12.0);
    const double expected = z * z / focal_baseline * disparity_sigma;  // |dz/dd| sigma_d
    CHECK(std::abs(stats.stddev - expected) / expected < 0.10);
    CHECK(std::abs(stats.mean) < 0.10 * expected);
    CHECK(stats.dropout < 0.01);
  }
  // Textureless: no match anywhere.
  const RenderOutput plain = RenderPlane(1.0, 0.0);
  CHECK(cv::countNonZero(SimulateDepth(sensor, plain, Camera(), 202)) == 0);
}

TEST_CASE("Stereo leaves occlusion holes left of a foreground object", "[sensor]") {
  SensorModel sensor;
  sensor.kind = SensorModel::Kind::kStereo;
  sensor.stereo.min_texture_std = 0.0;
  sensor.stereo.disparity_sigma_px = 0.0;
  EmbreeScene scene;
  const int box = scene.AddInstance(scene.AddMesh(MakeBox({0.2, 0.2, 0.01}), "board"), 1);
  const int wall = scene.AddInstance(scene.AddMesh(MakePlane(10, 10), "wall"), 0);
  scene.SetPose(box, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 0.75}));
  scene.SetPose(wall, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI), {0, 0, 1.5}));
  scene.Commit();
  const RenderOutput render = Renderer(scene).Render(Camera(), Lighting{});
  const cv::Mat measured = SimulateDepth(sensor, render, Camera(), 203);
  const int row = 120;
  int left_edge = -1;
  for (int column = 0; column < 320; ++column) {
    if (render.instance_ids.at<int>(row, column) == box) {
      left_edge = column;
      break;
    }
  }
  REQUIRE(left_edge > 0);
  const double focal_baseline = 300.0 * sensor.stereo.baseline;
  const double hole_width = focal_baseline / (0.745) - focal_baseline / 1.5;  // front face at 0.745
  int holes = 0;
  for (int column = left_edge - 40; column < left_edge; ++column) {
    if (measured.at<float>(row, column) == 0) ++holes;
  }
  CHECK(std::abs(holes - hole_width) <= 1.5);
  // Right of the board the wall is seen by both cameras.
  CHECK(measured.at<float>(row, 300) > 0);
}

TEST_CASE("RGB shot and read noise have the model's variance", "[sensor]") {
  RgbParameters parameters;
  parameters.shot_noise_gain = 0.0004;
  parameters.read_noise_sigma = 0.01;
  for (double level : {0.2, 0.6}) {
    const cv::Mat rgb(240, 320, CV_32FC3, cv::Scalar(level, level, level));
    const cv::Mat bgr = SimulateRgb(parameters, rgb, 301);
    cv::Scalar mean, stddev;
    cv::meanStdDev(bgr.reshape(1), mean, stddev);
    const double expected = std::sqrt(parameters.shot_noise_gain * level +
                                      parameters.read_noise_sigma * parameters.read_noise_sigma +
                                      1.0 / (12.0 * 255.0 * 255.0));
    CHECK(std::abs(stddev[0] / 255.0 - expected) / expected < 0.10);
    CHECK(std::abs(mean[0] / 255.0 - level) < 0.1 * expected);
  }
}

TEST_CASE("The same seed gives the same bytes and another seed differs", "[sensor]") {
  Material checker;
  checker.procedural.kind = ProceduralTexture::Kind::kChecker;
  const RenderOutput render = RenderPlane(1.2, 0.5, checker);
  for (SensorModel::Kind kind : {SensorModel::Kind::kTof, SensorModel::Kind::kStereo}) {
    SensorModel sensor;
    sensor.kind = kind;
    const cv::Mat a = SimulateDepth(sensor, render, Camera(), 7);
    const cv::Mat b = SimulateDepth(sensor, render, Camera(), 7);
    const cv::Mat c = SimulateDepth(sensor, render, Camera(), 8);
    CHECK(cv::countNonZero(a != b) == 0);
    CHECK(cv::countNonZero(a != c) > 0);
  }
  RgbParameters noisy;
  noisy.read_noise_sigma = 0.02;
  CHECK(cv::countNonZero(SimulateRgb(noisy, render.rgb, 9).reshape(1) !=
                         SimulateRgb(noisy, render.rgb, 9).reshape(1)) == 0);
}

TEST_CASE("Sensor JSON round-trips and rejects unknown keys and types", "[sensor]") {
  SensorModel sensor;
  sensor.kind = SensorModel::Kind::kTof;
  sensor.tof.axial_sigma_base = 0.002;
  sensor.rgb.motion_blur_samples = 4;
  const SensorModel back = SensorModel::FromJson(sensor.ToJson());
  CHECK(back.kind == SensorModel::Kind::kTof);
  CHECK(back.tof.axial_sigma_base == 0.002);
  CHECK(back.rgb.motion_blur_samples == 4);
  CHECK(back.ToJson() == sensor.ToJson());
  CHECK_THROWS_AS(SensorModel::FromJson({{"type", "lidar"}}), InputError);
  CHECK_THROWS_AS(SensorModel::FromJson({{"type", "tof"}, {"tof", {{"sigma", 1}}}}), InputError);
  CHECK_THROWS_WITH(SensorModel::FromJson({{"type", "tof"}, {"tof", {{"sigma", 1}}}}, "s.json"),
                    Catch::Contains("s.json") && Catch::Contains("sensor.tof.sigma") && Catch::Contains("unknown key"));
  CHECK_THROWS_WITH(SensorModel::FromJson({{"type", "perfect"}, {"tof", nlohmann::json::object()}}),
                    Catch::Contains("sensor.tof") && Catch::Contains("unknown key"));
  CHECK_THROWS_AS(SensorModel::FromJson({{"type", 3}}), InputError);
  CHECK_THROWS_AS(SensorModel::FromJson({{"rgb", {{"motion_blur_samples", 1.5}}}}), InputError);
  CHECK_THROWS_AS(SensorModel::FromJson({{"type", "tof"}, {"stereo", nlohmann::json::object()}}), InputError);
  CHECK_THROWS_AS(SensorModel::FromJson({{"type", "stereo"}, {"stereo", {{"baseline", -1.0}}}}), InputError);
}

}  // namespace
}  // namespace rrbench
