#include "dataset/scenarios/scenario_assets.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <array>

#include "dataset/bop/bop_models.h"
#include "dataset/core/content_hash.h"
#include "dataset/core/input_error.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/model_info.h"
#include "dataset/scenarios/panda_kinematics.h"
#include "dataset/core/random.h"
#include "dataset/render/renderer.h"
#include "dataset/core/surface_sampling.h"
#include "support/temporary_directory.h"
#include "dataset/test_meshes.h"

namespace rrbench {
namespace {

Eigen::AlignedBox3d Bounds(const Asset& asset) { return BoundingBox(asset.mesh.vertices); }

bool SameMesh(const Mesh& a, const Mesh& b) {
  if (a.vertices != b.vertices || a.triangles != b.triangles || a.normals != b.normals ||
      a.colors != b.colors || a.uvs != b.uvs || a.texture.size() != b.texture.size()) {
    return false;
  }
  return a.texture.empty() || cv::countNonZero(a.texture.reshape(1) != b.texture.reshape(1)) == 0;
}

// Smallest distance between two point sets (brute force; a few hundred points each).
double SetDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : a) {
    for (const Eigen::Vector3d& q : b) best = std::min(best, (p - q).squaredNorm());
  }
  return std::sqrt(best);
}

std::vector<Eigen::Vector3d> SurfacePointsIn(const Mesh& mesh, const Rigid3d& world_from_mesh,
                                             uint64_t seed) {
  std::vector<Eigen::Vector3d> points = SampleSurface(mesh, 1500, seed).points;
  for (Eigen::Vector3d& point : points) point = world_from_mesh * point;
  return points;
}

TEST_CASE("Every procedural asset builds a valid mesh with unit normals and colours in [0, 1]", "[assets]") {
  const std::vector<std::string> names = AssetLibrary::ProceduralNames();
  REQUIRE(names.size() == 20);
  for (const std::string& name : names) {
    INFO(name);
    const Asset asset = MakeProceduralAsset(name);
    CHECK(asset.name == name);
    REQUIRE_NOTHROW(asset.mesh.Check(name));
    REQUIRE_NOTHROW(asset.material.Check(name));
    REQUIRE(asset.mesh.normals.size() == asset.mesh.vertices.size());
    for (const Eigen::Vector3d& normal : asset.mesh.normals) REQUIRE(normal.norm() == Approx(1.0).margin(1e-9));
    for (const Eigen::Vector3d& color : asset.mesh.colors) {
      REQUIRE(color.minCoeff() >= 0.0);
      REQUIRE(color.maxCoeff() <= 1.0);
    }
    if (!asset.mesh.texture.empty()) {
      REQUIRE(asset.mesh.uvs.size() == asset.mesh.vertices.size());
      for (const Eigen::Vector2d& uv : asset.mesh.uvs) {
        REQUIRE(uv.minCoeff() >= 0.0);
        REQUIRE(uv.maxCoeff() <= 1.0);
      }
    }
    CHECK(asset.mesh.triangles.size() <= 3000);
    CHECK(SurfaceArea(asset.mesh) > 0.0);
  }
}

TEST_CASE("YCB objects have their published sizes, rest on z = 0 and are centred over the origin", "[assets]") {
  // Calli et al. 2015, Table 1 (x, y, z as placed; docs/scenarios.md "## Assets").
  const std::map<std::string, Eigen::Vector3d> sizes = {
      {"foam_brick", {0.050, 0.075, 0.050}},      {"cracker_box", {0.158, 0.060, 0.210}},
      {"sugar_box", {0.089, 0.038, 0.175}},       {"tomato_soup_can", {0.066, 0.066, 0.101}},
      {"mustard_bottle", {0.085, 0.050, 0.175}},  {"tuna_fish_can", {0.085, 0.085, 0.033}},
      {"gelatin_box", {0.085, 0.073, 0.028}},     {"potted_meat_can", {0.097, 0.050, 0.082}},
  };
  for (const auto& [name, size] : sizes) {
    INFO(name);
    const Eigen::AlignedBox3d box = Bounds(MakeProceduralAsset(name));
    CHECK((box.sizes() - size).cwiseAbs().maxCoeff() < 0.002);
    CHECK(box.min().z() == Approx(0.0).margin(1e-9));
    CHECK(std::abs(box.center().x()) < 0.002);
    CHECK(std::abs(box.center().y()) < 0.002);
  }
}

TEST_CASE("Printed packages carry a texture, multi-coloured assets colour every vertex", "[assets]") {
  for (const char* name : {"cracker_box", "sugar_box", "gelatin_box", "potted_meat_can",
                           "tomato_soup_can", "tuna_fish_can", "factory_floor", "lab_floor"}) {
    INFO(name);
    const Asset asset = MakeProceduralAsset(name);
    REQUIRE_FALSE(asset.mesh.texture.empty());
    // More than one colour is printed on it.
    cv::Scalar mean, deviation;
    cv::meanStdDev(asset.mesh.texture.reshape(1), mean, deviation);
    CHECK(deviation[0] > 5.0);
  }
  for (const char* name : {"mustard_bottle", "quad1", "quad2", "dingo_red", "ring_gate", "table"}) {
    INFO(name);
    const Asset asset = MakeProceduralAsset(name);
    REQUIRE(asset.mesh.colors.size() == asset.mesh.vertices.size());
    double spread = 0.0;
    for (const Eigen::Vector3d& color : asset.mesh.colors) {
      spread = std::max(spread, (color - asset.mesh.colors.front()).norm());
    }
    CHECK(spread > 0.1);
  }
}

TEST_CASE("Dingo robots have the published footprint, stand on their wheels and differ only in colour", "[assets]") {
  const Asset black = MakeProceduralAsset("dingo_black");
  for (const char* colour : {"black", "blue", "purple", "red", "teal", "yellow"}) {
    const std::string name = std::string("dingo_") + colour;
    INFO(name);
    const Asset dingo = MakeProceduralAsset(name);
    const Eigen::AlignedBox3d box = Bounds(dingo);
    CHECK(box.sizes().x() == Approx(0.681).margin(0.002));
    CHECK(box.sizes().y() == Approx(0.531).margin(0.002));
    CHECK(box.max().z() == Approx(0.274).margin(0.002));
    CHECK(box.min().z() == Approx(0.0).margin(1e-9));
    CHECK(std::abs(box.center().x()) < 1e-9);
    CHECK(std::abs(box.center().y()) < 1e-9);
    CHECK(dingo.mesh.vertices == black.mesh.vertices);
    if (name != "dingo_black") CHECK(dingo.mesh.colors != black.mesh.colors);
  }
  // The front is told from the back: the sensor mast stands in the front half.
  const Mesh& mesh = black.mesh;
  double mast_x = 0.0;
  int mast_vertices = 0;
  for (const Eigen::Vector3d& vertex : mesh.vertices) {
    if (vertex.z() > 0.2) mast_x += vertex.x(), ++mast_vertices;
  }
  REQUIRE(mast_vertices > 0);
  CHECK(mast_x / mast_vertices > 0.1);
}

TEST_CASE("The ring gate has a 1.0 m opening centred 1.5 m above the foot of its post", "[assets]") {
  const Asset gate = MakeProceduralAsset("ring_gate");
  const Eigen::AlignedBox3d box = Bounds(gate);
  CHECK(box.min().z() == Approx(0.0).margin(1e-9));
  CHECK(box.max().z() == Approx(1.5 + 0.6).margin(0.002));
  CHECK(box.sizes().x() == Approx(1.2).margin(0.002));
  CHECK(box.sizes().y() == Approx(0.4).margin(0.002));  // the foot plate; the ring is 0.1 m deep
  double opening = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& vertex : gate.mesh.vertices) {
    opening = std::min(opening, std::hypot(vertex.x(), vertex.z() - 1.5));
  }
  CHECK(2.0 * opening == Approx(1.0).margin(0.002));
}

// Renders one asset (obj_id 1) seen from a camera at `eye` whose axes in the world are the
// columns of `world_from_cam_rotation`; 64 x 64 pixels, the optical axis through pixel (32, 32).
RenderOutput RenderAsset(const Asset& asset, const Eigen::Matrix3d& world_from_cam_rotation,
                         const Eigen::Vector3d& eye, double focal) {
  EmbreeScene scene;
  const int instance = scene.AddInstance(scene.AddMesh(asset.mesh, asset.name), 1, asset.material);
  scene.SetPose(instance, Rigid3d(world_from_cam_rotation, eye).Inverse());
  scene.Commit();
  Intrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = focal;
  intrinsics.cx = intrinsics.cy = 32.0;
  intrinsics.width = intrinsics.height = 64;
  RenderOptions options;
  options.object_masks = false;
  options.shadows = false;
  Lighting lighting;
  lighting.lights = {DirectionalLight{{0.0, 0.0, 1.0}, {0.8, 0.8, 0.8}}};  // from the camera
  return Renderer(scene, RendererOptions{1}).Render(intrinsics, lighting, options);
}

TEST_CASE("Rendered: the ring gate is open in the middle and the cracker box shows its print", "[assets]") {
  {
    // From 3 m in front (+y), looking along -y at the ring centre: 1 pixel = 0.05 m there.
    Eigen::Matrix3d world_from_cam;
    world_from_cam.col(0) = -Eigen::Vector3d::UnitX();
    world_from_cam.col(1) = -Eigen::Vector3d::UnitZ();
    world_from_cam.col(2) = -Eigen::Vector3d::UnitY();
    const RenderOutput render =
        RenderAsset(MakeProceduralAsset("ring_gate"), world_from_cam, {0, 3, 1.5}, 60.0);
    for (const cv::Point& inside : {cv::Point(32, 32), cv::Point(23, 32), cv::Point(32, 41)}) {
      CHECK(render.depth.at<float>(inside) == 0.0f);
    }
    for (const cv::Point& on_ring : {cv::Point(21, 32), cv::Point(43, 32), cv::Point(32, 21)}) {
      CHECK(render.depth.at<float>(on_ring) == Approx(3.0).margin(0.06));
    }
  }
  {
    // The front (-y) face of the cracker box from 0.6 m: its red and its yellow print both show.
    Eigen::Matrix3d world_from_cam;
    world_from_cam.col(0) = Eigen::Vector3d::UnitX();
    world_from_cam.col(1) = -Eigen::Vector3d::UnitZ();
    world_from_cam.col(2) = Eigen::Vector3d::UnitY();
    const RenderOutput render =
        RenderAsset(MakeProceduralAsset("cracker_box"), world_from_cam, {0, -0.6, 0.105}, 150.0);
    int red = 0, yellow = 0;
    for (int row = 0; row < 64; ++row) {
      for (int column = 0; column < 64; ++column) {
        if (render.depth.at<float>(row, column) == 0.0f) continue;
        const cv::Vec3f rgb = render.rgb.at<cv::Vec3f>(row, column);
        if (rgb[0] > 2.5 * rgb[1] && rgb[0] > 2.5 * rgb[2]) ++red;
        if (rgb[1] > 0.6 * rgb[0] && rgb[0] > 2.5 * rgb[2]) ++yellow;
      }
    }
    CHECK(red > 100);
    CHECK(yellow > 100);
  }
}

TEST_CASE("Table and floors: the working surface is z = 0", "[assets]") {
  const Eigen::AlignedBox3d table = Bounds(MakeProceduralAsset("table"));
  CHECK(table.max().z() == Approx(0.0).margin(1e-9));
  CHECK(table.min().z() == Approx(-0.75).margin(1e-9));
  CHECK(table.sizes().x() == Approx(1.2).margin(1e-9));
  CHECK(table.sizes().y() == Approx(0.8).margin(1e-9));
  for (const auto& [name, size] : std::map<std::string, double>{{"factory_floor", 14.0}, {"lab_floor", 6.0}}) {
    INFO(name);
    const Eigen::AlignedBox3d floor = Bounds(MakeProceduralAsset(name));
    CHECK(floor.sizes().x() == Approx(size));
    CHECK(floor.sizes().y() == Approx(size));
    CHECK(floor.sizes().z() == 0.0);
    CHECK(floor.min().z() == 0.0);
  }
}

TEST_CASE("The two quadcopters differ in size and layout: quad1 is an X, quad2 a + with skids", "[assets]") {
  const Asset quad1 = MakeProceduralAsset("quad1"), quad2 = MakeProceduralAsset("quad2");
  const Eigen::AlignedBox3d box1 = Bounds(quad1), box2 = Bounds(quad2);
  // X: rotors centred at 0.125 m along the diagonals, radius 0.064 m.
  CHECK(box1.sizes().x() == Approx(2 * (0.125 / std::sqrt(2.0) + 0.064)).margin(0.002));
  // +: rotors 0.175 m out along x and y, radius 0.115 m.
  CHECK(box2.sizes().x() == Approx(2 * (0.175 + 0.115)).margin(0.002));
  CHECK(box2.sizes().z() > box1.sizes().z() + 0.05);  // landing skids
  // Rotors up: the highest point of each is a rotor disc above the centre.
  CHECK(box1.max().z() > 0.02);
  CHECK(box2.max().z() > 0.02);
  CHECK(quad1.mesh.colors.front() != quad2.mesh.colors.front());
}

TEST_CASE("Procedural assets are deterministic", "[assets]") {
  for (const std::string& name : AssetLibrary::ProceduralNames()) {
    INFO(name);
    CHECK(SameMesh(MakeProceduralAsset(name).mesh, MakeProceduralAsset(name).mesh));
  }
  const std::vector<Asset> first = MakePandaLinks(), second = MakePandaLinks();
  REQUIRE(first.size() == second.size());
  for (size_t i = 0; i < first.size(); ++i) CHECK(SameMesh(first[i].mesh, second[i].mesh));
  CHECK(SameMesh(MakeObstacleBox({1, 2, 1.5}, 7).mesh, MakeObstacleBox({1, 2, 1.5}, 7).mesh));
}

TEST_CASE("An unknown asset name fails naming the source and listing the known names", "[assets]") {
  try {
    MakeProceduralAsset("banana", "scenes/mini.json: objects[2].asset");
    FAIL("expected an InputError");
  } catch (const InputError& error) {
    const std::string message = error.what();
    CHECK(error.file() == "scenes/mini.json: objects[2].asset");
    CHECK(message.find("banana") != std::string::npos);
    for (const std::string& name : AssetLibrary::ProceduralNames()) {
      CHECK(message.find(name) != std::string::npos);
    }
  }
  testing::TemporaryDirectory folder;
  AssetLibrary library(folder.path());
  try {
    library.Get("banana", "scenes/x.json: robots[0].asset");
    FAIL("expected an InputError");
  } catch (const InputError& error) {
    const std::string message = error.what();
    CHECK(message.find("scenes/x.json: robots[0].asset") != std::string::npos);
    CHECK(message.find("dingo_teal") != std::string::npos);
  }
}

TEST_CASE("An assets folder that is missing or replaces nothing is an error naming it", "[assets]") {
  testing::TemporaryDirectory folder;
  const std::filesystem::path missing = folder.path() / "no_such_folder";
  try {
    AssetLibrary library(missing);
    FAIL("expected an InputError");
  } catch (const InputError& error) {
    CHECK(error.file() == missing.string());
    CHECK(std::string(error.what()).find("existing folder") != std::string::npos);
  }
  // Files named after no asset used: the check after planning names the folder and the names.
  { std::ofstream(folder.path() / "Cracker Box.obj") << "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n"; }
  AssetLibrary unused(folder.path());
  CHECK_NOTHROW(unused.CheckNothingIgnored());  // nothing asked for yet
  unused.Get("sugar_box");
  unused.Get("dingo_teal");
  try {
    unused.CheckNothingIgnored();
    FAIL("expected an InputError");
  } catch (const InputError& error) {
    const std::string message = error.what();
    CHECK(error.file() == folder.path().string());
    CHECK(message.find("sugar_box") != std::string::npos);
    CHECK(message.find("dingo_teal") != std::string::npos);
  }
  // One file used is enough; no folder at all is never an error.
  std::filesystem::copy_file(folder.path() / "Cracker Box.obj", folder.path() / "sugar_box.obj");
  AssetLibrary used(folder.path());
  used.Get("sugar_box");
  used.Get("dingo_teal");
  CHECK_NOTHROW(used.CheckNothingIgnored());
  AssetLibrary none;
  none.Get("sugar_box");
  CHECK_NOTHROW(none.CheckNothingIgnored());
}

TEST_CASE("The library caches assets and builds procedural ones without an assets folder", "[assets]") {
  AssetLibrary library;
  const Asset& first = library.Get("sugar_box");
  const Asset& second = library.Get("sugar_box");
  CHECK(&first == &second);
  CHECK(SameMesh(first.mesh, MakeProceduralAsset("sugar_box").mesh));
}

TEST_CASE("A mesh file in the assets folder replaces the procedural asset", "[assets]") {
  testing::TemporaryDirectory folder;
  {
    std::ofstream obj(folder.path() / "cracker_box.obj");
    obj << "v 0 0 0\nv 0.1 0 0\nv 0 0.2 0\nv 0 0 0.3\n"
           "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  AssetLibrary library(folder.path());
  const Asset& loaded = library.Get("cracker_box");
  CHECK(loaded.name == "cracker_box");
  CHECK(loaded.mesh.triangles.size() == 4);
  const Eigen::AlignedBox3d box = Bounds(loaded);
  CHECK(box.sizes().x() == Approx(0.1));
  CHECK(box.sizes().z() == Approx(0.3));
  // A name that is not procedural can come from a file too.
  std::filesystem::copy_file(folder.path() / "cracker_box.obj", folder.path() / "crate.obj");
  CHECK(library.Get("crate").mesh.triangles.size() == 4);
  // The file's units are honoured; bad load options fail at construction.
  MeshLoadOptions negative;
  negative.scale_to_metres = -1.0;
  CHECK_THROWS_AS(AssetLibrary(folder.path(), negative), InputError);
  MeshLoadOptions millimetres;
  millimetres.scale_to_metres = 0.001;
  AssetLibrary scaled(folder.path(), millimetres);
  CHECK(Bounds(scaled.Get("crate")).sizes().z() == Approx(0.0003));
  // An unreadable file is an error naming the file, not a silent fallback.
  testing::TemporaryDirectory broken;
  { std::ofstream(broken.path() / "sugar_box.stl") << "not a mesh"; }
  AssetLibrary broken_library(broken.path());
  try {
    broken_library.Get("sugar_box");
    FAIL("expected an InputError");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find("sugar_box.stl") != std::string::npos);
  }
  // Names without a file still resolve to the procedural asset.
  CHECK(library.Get("sugar_box").mesh.triangles.size() == MakeProceduralAsset("sugar_box").mesh.triangles.size());
}

// An OBJ of the box [0, x] x [0, y] x [0, z] (file units), centred in x and y.
void WriteCentredBoxObj(const std::filesystem::path& path, const Eigen::Vector3d& size) {
  const Mesh box = testing::BoxMesh(size, Eigen::Vector3d(-0.5 * size.x(), -0.5 * size.y(), 0.0));
  std::ofstream obj(path);
  obj.precision(17);
  for (const Eigen::Vector3d& v : box.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Eigen::Vector3i& t : box.triangles) obj << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("A mesh of implausible size for its asset is an error naming it, its size and the units key", "[assets]") {
  testing::TemporaryDirectory folder;
  // A 400 x 400 x 100 mm drone read as metres: 574 m across instead of quad2's 0.84 m.
  WriteCentredBoxObj(folder / "quad2.obj", {400, 400, 100});
  AssetLibrary library(folder.path());
  const std::string message = ErrorOf([&] { library.Get("quad2"); });
  CHECK_THAT(message, Catch::Contains("quad2.obj") && Catch::Contains("quad2") && Catch::Contains("574") &&
                          Catch::Contains("0.836 m") && Catch::Contains("units"));
  CHECK(message.find('\n') == std::string::npos);
  // Its sidecar gives the units: now 0.57 m, within a factor of 5.
  std::ofstream(folder / "quad2.asset.json") << R"({"units": "mm", "yaw_deg": 45})";
  AssetLibrary with_units(folder.path());
  const Eigen::AlignedBox3d box = Bounds(with_units.Get("quad2"));
  CHECK(box.sizes().z() == Approx(0.1));
  CHECK(box.sizes().x() == Approx(0.4 * std::sqrt(2.0)));
  // Too small is caught as well (a metre model read as millimetres); names not procedural are free.
  std::ofstream(folder / "quad2.asset.json", std::ios::trunc) << R"({"units": 1e-6})";
  CHECK_THAT(ErrorOf([&] { AssetLibrary(folder.path()).Get("quad2"); }), Catch::Contains("quad2.asset.json"));
  std::filesystem::copy_file(folder / "quad2.obj", folder / "hangar.obj");
  CHECK_NOTHROW(AssetLibrary(folder.path()).Get("hangar"));
}

TEST_CASE("An assets folder's sidecars and assets.json are read by the same rules and fail loudly", "[assets]") {
  testing::TemporaryDirectory folder;
  WriteCentredBoxObj(folder / "body.obj", {0.3, 0.2, 0.05});
  // A sidecar without a mesh beside it or in it.
  std::ofstream(folder / "quad1.asset.json") << R"({"units": "mm"})";
  CHECK_THAT(ErrorOf([&] { AssetLibrary library(folder.path()); }),
             Catch::Contains("quad1.asset.json") && Catch::Contains("mesh"));
  // A sidecar with an unknown key fails when the library is made, used or not.
  std::ofstream(folder / "quad1.asset.json", std::ios::trunc) << R"({"mesh": "body.obj", "unit": "mm"})";
  CHECK_THAT(ErrorOf([&] { AssetLibrary library(folder.path()); }),
             Catch::Contains("quad1.asset.json") && Catch::Contains("unit"));
  // A name given twice.
  std::ofstream(folder / "quad1.asset.json", std::ios::trunc) << R"({"mesh": "body.obj"})";
  std::ofstream(folder / "assets.json") << R"({"quad1": {"mesh": "body.obj"}})";
  CHECK_THAT(ErrorOf([&] { AssetLibrary library(folder.path()); }),
             Catch::Contains("quad1.asset.json") && Catch::Contains("assets.json"));
  std::filesystem::remove(folder / "quad1.asset.json");
  // assets.json alone: parts with colours, recorded with their hashes.
  WriteCentredBoxObj(folder / "prop.obj", {0.1, 0.1, 0.005});
  std::ofstream(folder / "assets.json", std::ios::trunc)
      << R"({"quad1": {"parts": [{"mesh": "body.obj", "colour": "black"},
                                 {"mesh": "prop.obj", "colour": "orange", "translation": [0.1, 0.1, 0.05]}]},
            "dingo_teal": {"mesh": "body.obj", "units": "m", "up_axis": "-z", "origin": "bbox_bottom"}})";
  AssetLibrary library(folder.path());
  const Asset& quad = library.Get("quad1");
  CHECK(quad.mesh.vertices.size() == 16);
  CHECK(quad.mesh.colors.size() == 16);
  CHECK(Bounds(library.Get("dingo_teal")).min().z() == Approx(0.0).margin(1e-12));
  library.Get("table");
  library.CheckNothingIgnored();
  const nlohmann::json records = library.Records();
  CHECK(records.at("table") == nlohmann::json{{"source", "procedural"}});
  CHECK(records.at("quad1").at("parts").size() == 2);
  CHECK(records.at("quad1").at("parts")[1].at("fnv1a") == FileContentHash(folder / "prop.obj"));
  CHECK(records.at("quad1").at("spec") == (folder / "assets.json").string() + ": quad1");
  CHECK(records.at("dingo_teal").at("origin") == "bbox_bottom");
  CHECK(records.at("dingo_teal").at("parts")[0].at("up_axis") == "-z");
  CHECK(records.at("dingo_teal").at("origin_shift_m")[2].get<double>() == Approx(0.05));
}

TEST_CASE("A BOP models folder is used through an assets.json name map, not silently", "[assets]") {
  testing::TemporaryDirectory folder;
  const std::filesystem::path models = folder / "ycbv" / "models";
  std::filesystem::create_directories(models);
  const Mesh can = testing::PrismMesh(24, 0.033, 0.101);
  WritePly(can, ModelPath(models, 4));
  WriteModelsInfo({{4, ComputeModelInfo(can)}}, models);
  // The dataset folder itself as --assets: its obj_NNNNNN.ply name no asset.
  CHECK_THAT(ErrorOf([&] { AssetLibrary library(folder / "ycbv"); }),
             Catch::Contains("assets.json") && Catch::Contains("obj_id"));
  CHECK_THAT(ErrorOf([&] { AssetLibrary library(models); }), Catch::Contains("assets.json"));
  // With the name map beside the models, in millimetres by default.
  std::ofstream(folder / "ycbv" / "assets.json") << R"({"tomato_soup_can": {"bop_models": "models", "obj_id": 4}})";
  AssetLibrary library(folder / "ycbv");
  const Eigen::AlignedBox3d box = Bounds(library.Get("tomato_soup_can"));
  CHECK(box.sizes().z() == Approx(0.101).epsilon(1e-6));
  CHECK(library.Records().at("tomato_soup_can").at("obj_id") == 4);
  CHECK_NOTHROW(library.CheckNothingIgnored());
}

TEST_CASE("A script entry for an asset the benchmark does not use is an error", "[assets]") {
  testing::TemporaryDirectory folder;
  WriteCentredBoxObj(folder / "link.obj", {0.1, 0.1, 0.2});
  AssetSpec spec = PlainAssetSpec(folder / "link.obj", MeshLoadOptions());
  spec.source = "scenes/mine.json: assets.panda_link3";
  AssetLibrary library;
  library.AddSpec("panda_link3", spec, "scenes/mine.json");
  spec.source = "scenes/mine.json: assets.sugar_box";
  library.AddSpec("sugar_box", spec, "scenes/mine.json");
  library.Get("sugar_box");
  library.Get("table");
  const std::string message = ErrorOf([&] { library.CheckNothingIgnored(); });
  CHECK_THAT(message, Catch::Contains("scenes/mine.json: assets.panda_link3") && Catch::Contains("not used") &&
                          Catch::Contains("sugar_box, table"));
  // A panda_ name that is no Panda part says which are.
  AssetLibrary typo;
  spec.source = "scenes/mine.json: assets.panda_link8";
  typo.AddSpec("panda_link8", spec, "scenes/mine.json");
  typo.Get("panda_link3");
  CHECK_THAT(ErrorOf([&] { typo.CheckNothingIgnored(); }),
             Catch::Contains("assets.panda_link8") && Catch::Contains("panda_link0") && Catch::Contains("panda_finger"));
  AssetLibrary used;
  used.AddSpec("sugar_box", spec, "scenes/mine.json");
  used.Get("sugar_box");
  CHECK_NOTHROW(used.CheckNothingIgnored());
  CHECK(used.Records().at("sugar_box").at("source") == "files");
}

TEST_CASE("Obstacle boxes stand on z = 0 with their size and a seeded industrial colour", "[assets]") {
  const Eigen::Vector3d size(1.2, 0.8, 2.0);
  std::vector<Eigen::Vector3d> colours;
  for (uint64_t seed = 0; seed < 12; ++seed) {
    const Asset box = MakeObstacleBox(size, seed);
    REQUIRE_NOTHROW(box.mesh.Check("obstacle"));
    REQUIRE_NOTHROW(box.material.Check("obstacle"));
    const Eigen::AlignedBox3d bounds = Bounds(box);
    CHECK((bounds.sizes() - size).norm() < 1e-12);
    CHECK(bounds.min().z() == Approx(0.0).margin(1e-12));
    CHECK(box.material.procedural.kind == ProceduralTexture::Kind::kStripes);
    colours.push_back(box.material.albedo);
  }
  std::sort(colours.begin(), colours.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  CHECK(std::unique(colours.begin(), colours.end()) - colours.begin() >= 3);
  CHECK_THROWS(MakeObstacleBox({1.0, -1.0, 1.0}, 1));
}

TEST_CASE("Panda links form a chain without gaps and the finger reaches the tool centre point", "[assets][panda]") {
  const std::vector<Asset> links = MakePandaLinks();
  REQUIRE(links.size() == 9);
  for (const Asset& link : links) {
    INFO(link.name);
    REQUIRE_NOTHROW(link.mesh.Check(link.name));
    REQUIRE_NOTHROW(link.material.Check(link.name));
    CHECK(link.mesh.colors.size() == link.mesh.vertices.size());
  }
  const Asset finger = MakePandaFinger();
  const Eigen::AlignedBox3d pad = Bounds(finger);
  CHECK((pad.min() - Eigen::Vector3d(-0.01, 0.0, -0.045)).norm() < 1e-12);
  CHECK((pad.max() - Eigen::Vector3d(0.01, 0.018, 0.0)).norm() < 1e-12);

  // The chain must hold at every configuration, not only at the one the offsets were taken at.
  Rng rng(8);
  std::vector<PandaJoints> configurations = {PandaKinematics::ReadyJoints()};
  for (int trial = 0; trial < 3; ++trial) {
    PandaJoints joints;
    for (int i = 0; i < 7; ++i) {
      joints[i] = rng.Uniform(PandaKinematics::LowerLimits()[i], PandaKinematics::UpperLimits()[i]);
    }
    configurations.push_back(joints);
  }
  for (const PandaJoints& joints : configurations) {
    const std::array<Rigid3d, 8> frames = PandaKinematics::LinkFrames(joints);
    std::vector<std::vector<Eigen::Vector3d>> parts;
    parts.push_back(SurfacePointsIn(links[8].mesh, Rigid3d::Identity(), 100));
    for (int i = 0; i < 8; ++i) parts.push_back(SurfacePointsIn(links[i].mesh, frames[i], 101 + i));
    const Rigid3d tcp = PandaKinematics::ToolCentrePoint(joints);
    parts.push_back(SurfacePointsIn(finger.mesh, tcp, 120));
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      INFO("part " << i << " to part " << i + 1);
      CHECK(SetDistance(parts[i], parts[i + 1]) < 0.01);
    }
    // The fingertip is at the tool centre point.
    CHECK(SetDistance(parts.back(), {tcp.translation}) < 0.01);
  }
  // Each link also reaches the origin of the next joint frame (no link is a stub).
  const std::array<Rigid3d, 8> ready = PandaKinematics::LinkFrames(PandaKinematics::ReadyJoints());
  for (int i = 0; i < 7; ++i) {
    INFO("link " << i + 1);
    const std::vector<Eigen::Vector3d> points = SurfacePointsIn(links[i].mesh, ready[i], 200 + i);
    CHECK(SetDistance(points, {ready[i + 1].translation}) < 0.07);
  }
}

}  // namespace
}  // namespace rrbench

namespace rrbench {
namespace {

Rigid3d RotX(double angle) { return Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitX(), angle), Eigen::Vector3d::Zero()); }
Rigid3d RotZ(double angle) { return Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), angle), Eigen::Vector3d::Zero()); }
Rigid3d Shift(double x, double y, double z) { return Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, z)); }

// The frames of franka_description's URDF (franka_ros, robots/common/franka_arm.xacro and
// franka_hand.xacro, as franka_robot.xacro joins them): joint origins xyz and rpy (all rolls).
struct UrdfFrames {
  std::array<Rigid3d, 8> links;  // panda_link1 ... panda_link8
  Rigid3d hand, left_finger, right_finger_visual;
};
UrdfFrames FrankaDescriptionFrames(const PandaJoints& q, double opening) {
  const double origins[7][4] = {{0, 0, 0.333, 0},         {0, 0, 0, -M_PI / 2},    {0, -0.316, 0, M_PI / 2},
                                {0.0825, 0, 0, M_PI / 2}, {-0.0825, 0.384, 0, -M_PI / 2}, {0, 0, 0, M_PI / 2},
                                {0.088, 0, 0, M_PI / 2}};
  UrdfFrames frames;
  Rigid3d link;  // panda_link0, the base
  for (int i = 0; i < 7; ++i) {
    link = link * Shift(origins[i][0], origins[i][1], origins[i][2]) * RotX(origins[i][3]) * RotZ(q[i]);
    frames.links[i] = link;
  }
  frames.links[7] = link * Shift(0, 0, 0.107);
  frames.hand = frames.links[7] * RotZ(-M_PI / 4);
  frames.left_finger = frames.hand * Shift(0, 0, 0.0584) * Shift(0, opening, 0);
  // The right finger's joint moves along -y and its visual is turned by pi about z.
  frames.right_finger_visual = frames.hand * Shift(0, 0, 0.0584) * Shift(0, -opening, 0) * RotZ(M_PI);
  return frames;
}

bool Near(const Rigid3d& a, const Rigid3d& b) {
  return (a.rotation - b.rotation).norm() < 1e-9 && (a.translation - b.translation).norm() < 1e-9;
}

TEST_CASE("The Panda's part frames are those of Franka's robot description", "[assets][panda]") {
  // A mesh of the description's link L, placed at (our pose of part L) * asset_from_description,
  // lands where the URDF puts it, at any joint angles and opening.
  Rng rng(15);
  for (int trial = 0; trial < 5; ++trial) {
    PandaJoints q;
    for (int i = 0; i < 7; ++i) q[i] = rng.Uniform(PandaKinematics::LowerLimits()[i], PandaKinematics::UpperLimits()[i]);
    const double opening = rng.Uniform(0.0, PandaKinematics::kFingerMaxOpening);
    const UrdfFrames urdf = FrankaDescriptionFrames(q, opening);
    const std::array<Rigid3d, 8> ours = PandaKinematics::LinkFrames(q);
    Rigid3d mount;
    for (int i = 0; i < 7; ++i) {
      REQUIRE(PandaAssetFromDescription("panda_link" + std::to_string(i + 1), mount));
      CHECK(Near(ours[i] * mount, urdf.links[i]));
    }
    REQUIRE(PandaAssetFromDescription("panda_link0", mount));
    CHECK(Near(mount, Rigid3d()));
    REQUIRE(PandaAssetFromDescription("panda_hand", mount));
    CHECK(Near(ours[7] * mount, urdf.hand));
    // The fingers as the Franka scene places MakePandaFinger (franka_scenario.cpp).
    const Rigid3d tcp = PandaKinematics::ToolCentrePoint(q);
    const Rigid3d left = tcp * Shift(0, opening, 0);
    const Rigid3d right = tcp * Rigid3d(AxisAngleRotation(Eigen::Vector3d::UnitZ(), M_PI), Eigen::Vector3d(0, -opening, 0));
    REQUIRE(PandaAssetFromDescription("panda_finger", mount));
    CHECK(Near(left * mount, urdf.left_finger));
    CHECK(Near(right * mount, urdf.right_finger_visual));
  }
  Rigid3d mount;
  CHECK_FALSE(PandaAssetFromDescription("panda_link8", mount));
  CHECK_FALSE(PandaAssetFromDescription("sugar_box", mount));
  CHECK(PandaPartNames().size() == 10);
}

TEST_CASE("A mesh replaces a Panda part in its description frame; a wrong one is refused", "[assets][panda]") {
  testing::TemporaryDirectory folder;
  // Procedural without a file: the very parts of MakePandaLinks and MakePandaFinger.
  AssetLibrary plain;
  const std::vector<Asset> links = MakePandaLinks();
  for (const Asset& link : links) CHECK(SameMesh(plain.Get(link.name).mesh, link.mesh));
  CHECK(SameMesh(plain.Get("panda_finger").mesh, MakePandaFinger().mesh));
  CHECK(plain.Records().at("panda_hand") == nlohmann::json{{"source", "procedural"}});

  // A hand 0.2 m across the fingers' direction (the description's hand frame has the fingers
  // along y), 0.06 thick, 0.07 high from the flange.
  WriteCentredBoxObj(folder / "panda_hand.obj", {0.06, 0.2, 0.07});
  WriteCentredBoxObj(folder / "panda_link4.obj", {0.12, 0.12, 0.3});
  AssetLibrary library(folder.path());
  const Eigen::AlignedBox3d hand = Bounds(library.Get("panda_hand"));
  // Turned by -45 degrees into the flange frame: a corner (0.03, 0.1) goes to
  // ((0.03 + 0.1) / sqrt 2, (0.1 - 0.03) / sqrt 2).
  CHECK(hand.max().x() == Approx(0.13 / std::sqrt(2.0)).margin(1e-9));
  CHECK(hand.max().y() == Approx(0.13 / std::sqrt(2.0)).margin(1e-9));
  CHECK(hand.max().z() == Approx(0.07).margin(1e-9));
  const nlohmann::json record = library.Records().at("panda_hand");
  CHECK(record.at("source") == "files");
  CHECK(record.at("asset_from_description").at("yaw_deg").get<double>() == Approx(-45.0));
  CHECK((Bounds(library.Get("panda_link4")).sizes() - Eigen::Vector3d(0.12, 0.12, 0.3)).norm() < 1e-6);
  CHECK_NOTHROW(library.CheckNothingIgnored());

  // Far from its link frame's origin (a link exported in the robot's base frame): refused.
  testing::TemporaryDirectory far;
  WriteCentredBoxObj(far / "panda_link6.obj", {0.1, 0.1, 0.1});
  {
    const Mesh box = LoadMesh(far / "panda_link6.obj");
    Mesh moved = TransformedMesh(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.4, 0.0, 0.9));
    WritePly(moved, far / "panda_link5.ply");  // in millimetres
    std::ofstream(far / "panda_link5.asset.json") << R"({"units": "mm"})";
  }
  AssetLibrary away(far.path());
  CHECK_NOTHROW(away.Get("panda_link6"));
  CHECK_THAT(ErrorOf([&] { away.Get("panda_link5"); }),
             Catch::Contains("panda_link5") && Catch::Contains("frame") && Catch::Contains("0.100 m"));
  // In millimetres read as metres: the size check names the units key.
  testing::TemporaryDirectory millimetres;
  WriteCentredBoxObj(millimetres / "panda_finger.obj", {20, 18, 45});
  CHECK_THAT(ErrorOf([&] { AssetLibrary(millimetres.path()).Get("panda_finger"); }),
             Catch::Contains("panda_finger") && Catch::Contains("units"));
}

}  // namespace
}  // namespace rrbench
