#include "dataset/render/renderer.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "dataset/render/embree_scene.h"
#include "dataset/core/input_error.h"
#include "dataset/render/material.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

Intrinsics TestCamera(int width = 160, int height = 120) {
  Intrinsics intrinsics;
  intrinsics.fx = 150.0;
  intrinsics.fy = 140.0;
  intrinsics.cx = 0.5 * (width - 1) + 3.3;
  intrinsics.cy = 0.5 * (height - 1) - 2.1;
  intrinsics.width = width;
  intrinsics.height = height;
  return intrinsics;
}

/// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

double DistanceToMesh(const Mesh& mesh, const Eigen::Vector3d& point) {
  double best = std::numeric_limits<double>::max();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d q = ClosestPointOnTriangle(point, mesh.vertices[t[0]],
                                                     mesh.vertices[t[1]], mesh.vertices[t[2]]);
    best = std::min(best, (q - point).norm());
  }
  return best;
}

Rigid3d RandomPoseInView(Rng& rng, double distance) {
  return Rigid3d(rng.UniformRotation(),
                 Eigen::Vector3d(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05),
                                 distance + rng.Uniform(-0.1, 0.1)));
}

bool IsSubset(const cv::Mat& inner, const cv::Mat& outer) {
  cv::Mat outside;
  cv::bitwise_and(inner, ~outer, outside);
  return cv::countNonZero(outside) == 0;
}

TEST_CASE("Back-projected perfect depth lands on the mesh surface", "[renderer]") {
  const std::vector<Mesh> meshes = {MakeBox({0.10, 0.06, 0.04}), MakeUvSphere(0.04, 24, 12),
                                    MakeCylinder(0.03, 0.08, 24)};
  EmbreeScene scene;
  std::vector<int> instances;
  for (size_t i = 0; i < meshes.size(); ++i) {
    instances.push_back(scene.AddInstance(scene.AddMesh(meshes[i], "mesh"), static_cast<int>(i) + 1));
  }
  const Renderer renderer(scene, {2});
  const Intrinsics intrinsics = TestCamera();
  Rng rng(11);
  double max_error = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<Rigid3d> poses;
    for (size_t i = 0; i < meshes.size(); ++i) {
      Rigid3d pose = RandomPoseInView(rng, 0.5 + 0.15 * i);
      pose.translation.x() += (static_cast<double>(i) - 1.0) * 0.09;
      poses.push_back(pose);
      scene.SetPose(instances[i], pose);
    }
    scene.Commit();
    const RenderOutput output = renderer.Render(intrinsics, Lighting{});
    REQUIRE(output.objects.size() == meshes.size());
    for (int row = 0; row < intrinsics.height; row += 2) {
      for (int column = 0; column < intrinsics.width; column += 2) {
        const int instance = output.instance_ids.at<int>(row, column);
        if (instance < 0) continue;
        REQUIRE(output.objects[instance].mask_visib.at<uint8_t>(row, column) == 255);
        const double depth = output.depth.at<float>(row, column);
        const Eigen::Vector3d point_in_cam =
            intrinsics.BackProject(Eigen::Vector2d(column, row), depth);
        const Eigen::Vector3d point_in_obj = poses[instance].Inverse() * point_in_cam;
        max_error = std::max(max_error, DistanceToMesh(meshes[instance], point_in_obj));
        ++checked;
      }
    }
  }
  CHECK(checked > 1000);
  CHECK(max_error < 1e-5);
}

TEST_CASE("A box's silhouette has the analytic area of its projected hull", "[renderer]") {
  const Eigen::Vector3d size(0.12, 0.08, 0.05);
  EmbreeScene scene;
  const int instance = scene.AddInstance(scene.AddMesh(MakeBox(size), "box"), 1);
  const Renderer renderer(scene);
  const Intrinsics intrinsics = TestCamera(320, 240);
  Rng rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const Rigid3d pose = RandomPoseInView(rng, 0.45);
    scene.SetPose(instance, pose);
    scene.Commit();
    const RenderOutput output = renderer.Render(intrinsics, Lighting{}, RenderOptions{});
    std::vector<cv::Point2f> projected;
    const Mesh box = MakeBox(size);
    for (const Eigen::Vector3d& vertex : box.vertices) {
      const Eigen::Vector2d pixel = intrinsics.Project(pose * vertex);
      projected.emplace_back(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()));
    }
    std::vector<cv::Point2f> hull;
    cv::convexHull(projected, hull);
    const double area = cv::contourArea(hull);
    REQUIRE(output.objects.size() == 1);
    const ObjectRender& object = output.objects[0];
    CHECK(object.px_count_in_image == object.info.px_count_all);  // fully in view
    CHECK(std::abs(object.info.px_count_all - area) / area < 0.005);
    CHECK(object.info.visib_fract == 1.0);
  }
}

/// bop_toolkit's calc_gt_info by brute force: the object alone on a 3x canvas, and the
/// visibility rule of visib_mode "bop19" on distance images.
GtInfo BruteForceGtInfo(const Renderer& renderer, int mesh_index, const Rigid3d& pose,
                        const Intrinsics& intrinsics, const cv::Mat& scene_depth, double delta) {
  Intrinsics large = intrinsics;
  large.cx += intrinsics.width;
  large.cy += intrinsics.height;
  large.width *= 3;
  large.height *= 3;
  const cv::Mat depth_large = renderer.RenderObjectDepth(mesh_index, pose, large, true);
  GtInfo info;
  int min_x = 1 << 30, min_y = 1 << 30, max_x = -(1 << 30), max_y = -(1 << 30);
  int vmin_x = 1 << 30, vmin_y = 1 << 30, vmax_x = -(1 << 30), vmax_y = -(1 << 30);
  for (int row = 0; row < large.height; ++row) {
    for (int column = 0; column < large.width; ++column) {
      const float d = depth_large.at<float>(row, column);
      if (d <= 0) continue;
      ++info.px_count_all;
      const int x = column - intrinsics.width, y = row - intrinsics.height;
      min_x = std::min(min_x, x), max_x = std::max(max_x, x);
      min_y = std::min(min_y, y), max_y = std::max(max_y, y);
      if (x < 0 || y < 0 || x >= intrinsics.width || y >= intrinsics.height) continue;
      const float s = scene_depth.at<float>(y, x);
      if (s > 0) ++info.px_count_valid;
      const Eigen::Vector3d ray((x - intrinsics.cx) / intrinsics.fx,
                                (y - intrinsics.cy) / intrinsics.fy, 1.0);
      const double dist_gt = d * ray.norm(), dist_im = s * ray.norm();
      if (dist_gt - dist_im <= delta || s == 0) {
        ++info.px_count_visib;
        vmin_x = std::min(vmin_x, x), vmax_x = std::max(vmax_x, x);
        vmin_y = std::min(vmin_y, y), vmax_y = std::max(vmax_y, y);
      }
    }
  }
  info.visib_fract = info.px_count_all > 0
                         ? static_cast<double>(info.px_count_visib) / info.px_count_all
                         : 0.0;
  if (info.px_count_visib > 0) {
    info.bbox_obj = {min_x, min_y, max_x - min_x, max_y - min_y};
    info.bbox_visib = {vmin_x, vmin_y, vmax_x - vmin_x, vmax_y - vmin_y};
  }
  return info;
}

TEST_CASE("GtInfo equals a brute-force count, also out of view, and visible is within amodal",
          "[renderer]") {
  EmbreeScene scene;
  const int box_mesh = scene.AddMesh(MakeBox({0.08, 0.08, 0.08}), "box");
  const int sphere_mesh = scene.AddMesh(MakeUvSphere(0.05), "sphere");
  const int floor_mesh = scene.AddMesh(MakePlane(2.0, 2.0), "floor");
  const int box = scene.AddInstance(box_mesh, 1);
  const int sphere = scene.AddInstance(sphere_mesh, 2);
  const int far_box = scene.AddInstance(box_mesh, 3);
  const int floor = scene.AddInstance(floor_mesh, 0);
  const Renderer renderer(scene);
  const Intrinsics intrinsics = TestCamera();
  Rng rng(13);
  const double delta = 0.015;
  for (int trial = 0; trial < 8; ++trial) {
    std::vector<Rigid3d> poses(4);
    poses[box] = Rigid3d(rng.UniformRotation(), {rng.Uniform(-0.3, 0.3), rng.Uniform(-0.2, 0.2),
                                                  rng.Uniform(0.5, 0.7)});
    // The sphere in front of the box and partly covering it; sometimes touching within delta.
    poses[sphere] = Rigid3d(Eigen::Matrix3d::Identity(),
                            poses[box].translation +
                                Eigen::Vector3d(rng.Uniform(-0.06, 0.06), rng.Uniform(-0.06, 0.06),
                                                -rng.Uniform(0.06, 0.15)));
    // Wholly out of view on even trials (right of the image, inside the 3x canvas).
    poses[far_box] = Rigid3d(rng.UniformRotation(),
                             {trial % 2 == 0 ? 0.9 : 0.32, rng.Uniform(-0.1, 0.1), 0.8});
    poses[floor] = Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI), {0, 0, 0.9});
    for (int instance = 0; instance < 4; ++instance) scene.SetPose(instance, poses[instance]);
    scene.Commit();
    const RenderOutput output = renderer.Render(intrinsics, Lighting{});
    REQUIRE(output.objects.size() == 3);
    for (const ObjectRender& object : output.objects) {
      INFO("trial " << trial << " instance " << object.instance);
      CHECK(IsSubset(object.mask_visib, object.mask));
      CHECK(cv::countNonZero(object.mask) == object.px_count_in_image);
      CHECK(cv::countNonZero(object.mask_visib) == object.info.px_count_visib);
      const GtInfo expected =
          BruteForceGtInfo(renderer, scene.instance_mesh(object.instance),
                           poses[object.instance], intrinsics, output.depth, delta);
      CHECK(object.info.px_count_all == expected.px_count_all);
      CHECK(object.info.px_count_valid == expected.px_count_valid);
      CHECK(object.info.px_count_visib == expected.px_count_visib);
      CHECK(object.info.visib_fract == expected.visib_fract);
      CHECK(object.info.bbox_obj == expected.bbox_obj);
      CHECK(object.info.bbox_visib == expected.bbox_visib);
    }
    const ObjectRender& far = output.objects[2];
    if (trial % 2 == 0) {  // out of view, not occluded: silhouette outside the image
      CHECK(far.info.px_count_all > 0);
      CHECK(far.px_count_in_image == 0);
      CHECK(far.info.visib_fract == 0.0);
      CHECK(far.info.bbox_obj[0] == -1);
    }
  }
}

TEST_CASE("Objects behind or through the camera plane get exact GtInfo", "[renderer]") {
  EmbreeScene scene;
  const int rod_mesh = scene.AddMesh(MakeBox({0.06, 0.06, 1.0}), "rod");
  const int rod = scene.AddInstance(rod_mesh, 1);
  const int behind = scene.AddInstance(scene.AddMesh(MakeUvSphere(0.1), "sphere"), 2);
  const Renderer renderer(scene);
  const Intrinsics intrinsics = TestCamera();
  Rng rng(15);
  for (int trial = 0; trial < 6; ++trial) {
    // A rod from behind the camera to 0.4 m in front of it, beside the optical axis.
    const Rigid3d rod_pose(AxisAngleRotation(rng.UnitVector(), rng.Uniform(0.0, 0.3)),
                           {rng.Uniform(-0.15, 0.15), rng.Uniform(-0.1, 0.1), -0.1});
    scene.SetPose(rod, rod_pose);
    scene.SetPose(behind, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, -0.5}));
    scene.Commit();
    const RenderOutput output = renderer.Render(intrinsics, Lighting{});
    REQUIRE(output.objects.size() == 2);
    const GtInfo expected =
        BruteForceGtInfo(renderer, rod_mesh, rod_pose, intrinsics, output.depth, 0.015);
    CHECK(expected.px_count_all > 0);
    CHECK(output.objects[0].info.px_count_all == expected.px_count_all);
    CHECK(output.objects[0].info.px_count_visib == expected.px_count_visib);
    CHECK(output.objects[0].info.bbox_obj == expected.bbox_obj);
    CHECK(output.objects[1].info.px_count_all == 0);
    CHECK(output.objects[1].info.visib_fract == 0.0);
  }
}

TEST_CASE("The fast path equals the reference path on depth, ids and masks", "[renderer]") {
  EmbreeScene scene;
  const int box_mesh = scene.AddMesh(MakeBox({0.1, 0.07, 0.05}), "box");
  const int sphere_mesh = scene.AddMesh(MakeUvSphere(0.05), "sphere");
  const int cylinder_mesh = scene.AddMesh(MakeCylinder(0.03, 0.1), "cylinder");
  const int floor_mesh = scene.AddMesh(MakePlane(2.0, 2.0, 4), "floor");
  Material checker;
  checker.procedural.kind = ProceduralTexture::Kind::kChecker;
  scene.AddInstance(box_mesh, 1, checker);
  scene.AddInstance(sphere_mesh, 2);
  scene.AddInstance(cylinder_mesh, 3);
  scene.AddInstance(floor_mesh, 0);
  const Renderer renderer(scene, {2});
  const Intrinsics intrinsics = TestCamera(157, 103);  // not a multiple of the tile size
  Rng rng(14);
  for (int trial = 0; trial < 4; ++trial) {
    for (int instance = 0; instance < 3; ++instance) {
      Rigid3d pose = RandomPoseInView(rng, 0.5);
      pose.translation.x() += (instance - 1) * 0.08;
      scene.SetPose(instance, pose);
    }
    scene.SetPose(3, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), 0.8 * M_PI), {0, 0, 0.8}));
    scene.Commit();
    RenderOptions fast, reference;
    reference.reference = true;
    const RenderOutput a = renderer.Render(intrinsics, Lighting{}, fast);
    const RenderOutput b = renderer.Render(intrinsics, Lighting{}, reference);
    CHECK(cv::norm(a.depth, b.depth, cv::NORM_INF) < 1e-6);
    CHECK(cv::countNonZero(a.instance_ids != b.instance_ids) == 0);
    CHECK(cv::norm(a.rgb, b.rgb, cv::NORM_INF) < 1e-4);
    CHECK(a.ray_count == b.ray_count);
    REQUIRE(a.objects.size() == b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) {
      CHECK(cv::countNonZero(a.objects[i].mask != b.objects[i].mask) == 0);
      CHECK(cv::countNonZero(a.objects[i].mask_visib != b.objects[i].mask_visib) == 0);
      CHECK(a.objects[i].info.px_count_all == b.objects[i].info.px_count_all);
    }
  }
}

TEST_CASE("Shadows darken the floor behind an object and only with shadow rays", "[renderer]") {
  EmbreeScene scene;
  const int box = scene.AddInstance(scene.AddMesh(MakeBox({0.1, 0.1, 0.1}), "box"), 1);
  const int floor = scene.AddInstance(scene.AddMesh(MakePlane(3, 3), "floor"), 0);
  scene.SetPose(box, Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 0.6}));
  scene.SetPose(floor, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI), {0, 0, 0.9}));
  scene.Commit();
  const Renderer renderer(scene);
  Lighting lighting;
  lighting.lights = {DirectionalLight{{0.25, 0, 1}, {1, 1, 1}}};  // oblique: shadow beside the box
  lighting.ambient = {0.1, 0.1, 0.1};
  const Intrinsics intrinsics = TestCamera();
  RenderOptions with_shadows, without_shadows;
  without_shadows.shadows = false;
  const RenderOutput shadowed = renderer.Render(intrinsics, lighting, with_shadows);
  const RenderOutput lit = renderer.Render(intrinsics, lighting, without_shadows);
  int shadow_pixels = 0;
  for (int row = 0; row < intrinsics.height; ++row) {
    for (int column = 0; column < intrinsics.width; ++column) {
      if (shadowed.instance_ids.at<int>(row, column) != floor) continue;
      const float dark = shadowed.rgb.at<cv::Vec3f>(row, column)[0];
      const float bright = lit.rgb.at<cv::Vec3f>(row, column)[0];
      CHECK(dark <= bright);
      if (dark < 0.5f * bright) ++shadow_pixels;
    }
  }
  CHECK(shadow_pixels > 0);
}

TEST_CASE("UV textures keep their orientation, vertex colours and checkers show", "[renderer]") {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / "rrbench_renderer_texture_test";
  std::filesystem::create_directories(folder);
  cv::Mat texture(2, 2, CV_8UC3);
  texture.at<cv::Vec3b>(0, 0) = {0, 0, 255};    // top-left red (BGR)
  texture.at<cv::Vec3b>(0, 1) = {0, 255, 0};    // top-right green
  texture.at<cv::Vec3b>(1, 0) = {255, 0, 0};    // bottom-left blue
  texture.at<cv::Vec3b>(1, 1) = {255, 255, 255};
  cv::resize(texture, texture, cv::Size(32, 32), 0, 0, cv::INTER_NEAREST);  // sharp quadrants
  cv::imwrite((folder / "texture.png").string(), texture);
  Mesh plane = MakePlane(0.4, 0.4);
  plane.texture = LoadTexture(folder / "texture.png");
  EmbreeScene scene;
  const int instance = scene.AddInstance(scene.AddMesh(plane, "plane"), 1);
  // Facing the camera, upright: object +y maps to image up.
  scene.SetPose(instance, Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), M_PI), {0, 0, 0.5}));
  scene.Commit();
  const Renderer renderer(scene);
  Lighting flat;
  flat.lights.clear();
  flat.ambient = {1, 1, 1};
  Intrinsics intrinsics = TestCamera();
  intrinsics.cx = 79.5;
  intrinsics.cy = 59.5;
  const RenderOutput output = renderer.Render(intrinsics, flat);
  auto rgb_at = [&](int column, int row) { return output.rgb.at<cv::Vec3f>(row, column); };
  // The plane spans +-0.2 m at 0.5 m: +-60 px horizontally, +-56 px vertically.
  CHECK(rgb_at(40, 20)[0] > 0.9f);   // top-left quadrant red
  CHECK(rgb_at(40, 20)[1] < 0.1f);
  CHECK(rgb_at(120, 20)[1] > 0.9f);  // top-right green
  CHECK(rgb_at(40, 100)[2] > 0.9f);  // bottom-left blue
  CHECK(rgb_at(120, 100)[0] > 0.9f);
  CHECK(rgb_at(120, 100)[2] > 0.9f);

  Mesh colored = MakeBox({0.1, 0.1, 0.1});
  colored.colors.assign(colored.vertices.size(), Eigen::Vector3d(0.2, 0.6, 0.4));
  EmbreeScene scene2;
  Material checker;
  checker.procedural.kind = ProceduralTexture::Kind::kChecker;
  checker.procedural.period = 0.01;
  const int a = scene2.AddInstance(scene2.AddMesh(colored, "coloured box"), 1);
  const int b = scene2.AddInstance(scene2.AddMesh(MakeBox({0.1, 0.1, 0.1}), "box"), 2, checker);
  scene2.SetPose(a, Rigid3d(Eigen::Matrix3d::Identity(), {-0.08, 0, 0.5}));
  scene2.SetPose(b, Rigid3d(Eigen::Matrix3d::Identity(), {0.08, 0, 0.5}));
  scene2.Commit();
  const RenderOutput output2 = Renderer(scene2).Render(intrinsics, flat);
  const cv::Vec3f vertex_colour = output2.rgb.at<cv::Vec3f>(60, 55);
  CHECK(vertex_colour[0] == Approx(0.2f).margin(1e-5));
  CHECK(vertex_colour[1] == Approx(0.6f).margin(1e-5));
  int light = 0, dark = 0;
  for (int column = 90; column < 130; ++column) {
    const float value = output2.rgb.at<cv::Vec3f>(60, column)[0];
    if (value > 0.8f) ++light;
    if (value > 0.05f && value < 0.2f) ++dark;
  }
  CHECK(light > 5);
  CHECK(dark > 5);
  std::filesystem::remove_all(folder);
}

TEST_CASE("A crop of the intrinsics renders the same pixels as the full image", "[renderer]") {
  EmbreeScene scene;
  const int mesh = scene.AddMesh(MakeUvSphere(0.05), "sphere");
  const Renderer renderer(scene);
  const Intrinsics full = TestCamera();
  const Rigid3d pose(Eigen::Matrix3d::Identity(), {0.02, -0.01, 0.5});
  const cv::Mat depth_full = renderer.RenderObjectDepth(mesh, pose, full);
  Intrinsics crop = full;
  crop.cx -= 50;
  crop.cy -= 30;
  crop.width = 60;
  crop.height = 50;
  const cv::Mat depth_crop = renderer.RenderObjectDepth(mesh, pose, crop);
  CHECK(cv::norm(depth_crop, depth_full(cv::Rect(50, 30, 60, 50)), cv::NORM_INF) == 0.0);
  CHECK(cv::countNonZero(depth_crop) > 100);
}

TEST_CASE("Bad input is a clear InputError", "[renderer]") {
  EmbreeScene scene;
  Mesh empty = MakeBox({0.1, 0.1, 0.1});
  empty.triangles.clear();
  CHECK_THROWS_AS(scene.AddMesh(empty, "empty.ply"), InputError);
  Mesh not_finite = MakeBox({0.1, 0.1, 0.1});
  not_finite.vertices[3].y() = std::nan("");
  CHECK_THROWS_AS(scene.AddMesh(not_finite, "nan.ply"), InputError);
  const std::filesystem::path garbage =
      std::filesystem::temp_directory_path() / "rrbench_not_an_image.png";
  std::ofstream(garbage) << "not a png";
  CHECK_THROWS_AS(LoadTexture(garbage), InputError);
  CHECK_THROWS_AS(LoadTexture("/nonexistent/texture.png"), InputError);
  std::filesystem::remove(garbage);
  scene.AddInstance(scene.AddMesh(MakeBox({0.1, 0.1, 0.1}), "box"), 1);
  scene.Commit();
  const Renderer renderer(scene);
  Intrinsics zero_focal = TestCamera();
  zero_focal.fx = 0.0;
  CHECK_THROWS_AS(renderer.Render(zero_focal, Lighting{}), InputError);
  CHECK_THROWS_AS(renderer.RenderObjectDepth(0, Rigid3d(), zero_focal), InputError);
  Lighting bad_light;
  bad_light.lights = {DirectionalLight{{0, 0, 0}, {1, 1, 1}}};
  CHECK_THROWS_AS(renderer.Render(TestCamera(), bad_light), InputError);
}

}  // namespace
}  // namespace rrbench
