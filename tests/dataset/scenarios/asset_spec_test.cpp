#include "dataset/scenarios/asset_spec.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <map>

#include "dataset/bop/bop_models.h"
#include "dataset/core/content_hash.h"
#include "dataset/core/input_error.h"
#include "dataset/core/model_info.h"
#include "dataset/scenarios/scenario_script.h"
#include "support/temporary_directory.h"
#include "dataset/test_meshes.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

// An OBJ of the box [0, x] x [0, y] x [0, z] (file units) shifted by `origin`.
void WriteBoxObj(const fs::path& path, const Eigen::Vector3d& size, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  const Mesh box = testing::BoxMesh(size, origin);
  std::ofstream obj(path);
  obj.precision(17);
  for (const Eigen::Vector3d& v : box.vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const Eigen::Vector3i& t : box.triangles) obj << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

AssetSpec Parse(const std::string& text, const fs::path& base_dir, const fs::path& default_mesh = {}) {
  const nlohmann::json document = nlohmann::json::parse(text);
  return ParseAssetSpec(JsonReader(document, "spec.json"), base_dir, default_mesh);
}

Eigen::AlignedBox3d BoundsOf(const std::string& text, const fs::path& base_dir) {
  return BoundingBox(LoadAssetSpec(Parse(text, base_dir)).mesh.vertices);
}

std::string ErrorOf(const std::string& text, const fs::path& base_dir) {
  try {
    Parse(text, base_dir);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("Asset specs bring files in other units and up axes into metres, +z up", "[asset_spec]") {
  testing::TemporaryDirectory folder;
  // 10 x 20 x 30 file units, so every axis is told apart by its length.
  WriteBoxObj(folder / "box.obj", {10, 20, 30});
  const std::map<std::string, double> units = {{"\"m\"", 1.0}, {"\"mm\"", 0.001}, {"\"cm\"", 0.01},
                                               {"\"in\"", 0.0254}, {"0.00254", 0.00254}};
  for (const auto& [name, scale] : units) {
    INFO("units " << name);
    const Eigen::AlignedBox3d box = BoundsOf(R"({"mesh": "box.obj", "units": )" + name + "}", folder.path());
    CHECK((box.sizes() - scale * Eigen::Vector3d(10, 20, 30)).norm() < 1e-12);
  }
  // The up axis goes to +z: its extent becomes z, on the side the axis points to.
  struct Case {
    std::string up;
    double z_min, z_max;
  };
  for (const Case& test : {Case{"+z", 0, 30}, Case{"-z", -30, 0}, Case{"+y", 0, 20}, Case{"-y", -20, 0},
                           Case{"+x", 0, 10}, Case{"-x", -10, 0}, Case{"y", 0, 20}}) {
    INFO("up " << test.up);
    const Eigen::AlignedBox3d box = BoundsOf(R"({"mesh": "box.obj", "up_axis": ")" + test.up + "\"}", folder.path());
    CHECK(box.min().z() == Approx(test.z_min).margin(1e-9));
    CHECK(box.max().z() == Approx(test.z_max).margin(1e-9));
    CHECK(box.volume() == Approx(6000.0));
  }
  // Yaw turns about +z after the up axis: +x goes to +y at 90 degrees.
  const Eigen::AlignedBox3d turned = BoundsOf(R"({"mesh": "box.obj", "yaw_deg": 90})", folder.path());
  CHECK(turned.min().x() == Approx(-20.0));
  CHECK(turned.max().y() == Approx(10.0));
  CHECK(turned.min().y() == Approx(0.0).margin(1e-9));
  // Origin rules, applied last.
  WriteBoxObj(folder / "offset.obj", {10, 20, 30}, {5, 5, 5});
  const Eigen::AlignedBox3d authored = BoundsOf(R"({"mesh": "offset.obj"})", folder.path());
  CHECK(authored.min().x() == Approx(5.0));
  const Eigen::AlignedBox3d centred = BoundsOf(R"({"mesh": "offset.obj", "origin": "bbox_center"})", folder.path());
  CHECK(centred.center().norm() < 1e-9);
  const Eigen::AlignedBox3d bottom =
      BoundsOf(R"({"mesh": "offset.obj", "origin": "bbox_bottom", "units": "mm", "up_axis": "+y"})", folder.path());
  CHECK(bottom.min().z() == Approx(0.0).margin(1e-12));
  CHECK(bottom.center().head<2>().norm() < 1e-12);
  CHECK(bottom.sizes().z() == Approx(0.02));
}

TEST_CASE("Asset specs reject unknown keys and bad values with one line naming file and field", "[asset_spec]") {
  testing::TemporaryDirectory folder;
  WriteBoxObj(folder / "box.obj", {1, 1, 1});
  struct Case {
    std::string text, field;
  };
  for (const Case& test : {Case{R"({"mesh": "box.obj", "scale": 2})", "scale"},
                           Case{R"({"mesh": "box.obj", "units": "furlong"})", "units"},
                           Case{R"({"mesh": "box.obj", "units": -1})", "units"},
                           Case{R"({"mesh": "box.obj", "up_axis": "+w"})", "up_axis"},
                           Case{R"({"mesh": "box.obj", "origin": "centre"})", "origin"},
                           Case{R"({"mesh": "box.obj", "yaw_deg": "north"})", "yaw_deg"},
                           Case{R"({"mesh": "box.obj", "colour": "mauve"})", "colour"},
                           Case{R"({"mesh": "nothere.obj"})", "mesh"},
                           Case{R"({"mesh": "box.obj", "parts": [{"mesh": "box.obj"}]})", "mesh, parts or bop_models"},
                           Case{R"({"units": "mm"})", "mesh, parts or bop_models"},
                           Case{R"({"parts": [{"mesh": "box.obj", "translate": [0, 0, 1]}]})", "translate"},
                           Case{R"({"parts": []})", "parts"},
                           Case{R"({"mesh": "box.obj", "obj_id": 3})", "obj_id"}}) {
    INFO(test.text);
    const std::string message = ErrorOf(test.text, folder.path());
    CHECK_THAT(message, Catch::Contains("spec.json") && Catch::Contains(test.field) && Catch::Contains("expected"));
    CHECK(message.find('\n') == std::string::npos);
  }
  CHECK(ErrorOf(R"({"mesh": "box.obj", "units": "in", "up_axis": "-x", "yaw_deg": 10, "origin": "bbox_bottom"})",
                folder.path())
            .empty());
}

TEST_CASE("A scenario script's assets entry and a sidecar are read by the same rules", "[asset_spec]") {
  testing::TemporaryDirectory folder;
  WriteBoxObj(folder / "box.obj", {100, 200, 300});
  const std::string spec = R"({"mesh": "box.obj", "units": "mm", "up_axis": "-y", "yaw_deg": 30, "origin": "bbox_center"})";
  std::ofstream(folder / "script.json") << R"({"family": "franka", "assets": {"crate": )" + spec + "}}";
  const ScenarioScript script = ReadScenarioScript(folder / "script.json");
  REQUIRE(script.asset_files.count("crate") == 1);
  const Mesh from_script = LoadAssetSpec(script.asset_files.at("crate")).mesh;
  const Mesh from_sidecar = LoadAssetSpec(Parse(spec, folder.path())).mesh;
  CHECK(from_script.vertices == from_sidecar.vertices);
  CHECK(from_script.normals == from_sidecar.normals);
  // The script's errors go through the same function: a bad unit names the script and key path.
  std::ofstream(folder / "bad.json", std::ios::trunc)
      << R"({"family": "franka", "assets": {"crate": {"mesh": "box.obj", "units": "yards"}}})";
  try {
    ReadScenarioScript(folder / "bad.json");
    FAIL("expected an InputError");
  } catch (const InputError& error) {
    CHECK_THAT(std::string(error.what()), Catch::Contains("bad.json") && Catch::Contains("assets.crate.units"));
  }
}

TEST_CASE("A two-part asset keeps each part's colour and placement", "[asset_spec]") {
  testing::TemporaryDirectory folder;
  WriteBoxObj(folder / "body.obj", {200, 200, 50}, {-100, -100, -25});
  WriteBoxObj(folder / "prop.obj", {0.1, 0.1, 0.01}, {-0.05, -0.05, 0});
  const LoadedAssetMesh loaded = LoadAssetSpec(Parse(R"({"units": "mm", "parts": [
      {"mesh": "body.obj", "colour": "teal"},
      {"mesh": "prop.obj", "units": "m", "translation": [0.1, 0.1, 0.03], "rotation_deg": [0, 0, 45]},
      {"mesh": "prop.obj", "units": "m", "colour": "orange", "translation": [-0.1, -0.1, 0.03]}]})",
                                                     folder.path()));
  const Mesh& mesh = loaded.mesh;
  REQUIRE(mesh.vertices.size() == 24);
  CHECK(mesh.triangles.size() == 36);
  REQUIRE(mesh.colors.size() == 24);
  Eigen::Vector3d teal, orange;
  REQUIRE(AssetColour("teal", teal));
  REQUIRE(AssetColour("orange", orange));
  for (int i = 0; i < 8; ++i) CHECK(mesh.colors[i] == teal);
  for (int i = 8; i < 16; ++i) CHECK(mesh.colors[i] == Eigen::Vector3d::Constant(0.7));  // no colour: default grey
  for (int i = 16; i < 24; ++i) CHECK(mesh.colors[i] == orange);
  const Eigen::AlignedBox3d body = BoundingBox({mesh.vertices.begin(), mesh.vertices.begin() + 8});
  CHECK((body.sizes() - Eigen::Vector3d(0.2, 0.2, 0.05)).norm() < 1e-12);
  const Eigen::AlignedBox3d prop = BoundingBox({mesh.vertices.begin() + 8, mesh.vertices.begin() + 16});
  CHECK((prop.center() - Eigen::Vector3d(0.1, 0.1, 0.035)).norm() < 1e-6);  // OBJ numbers read as float
  CHECK(prop.sizes().x() == Approx(0.1 * std::sqrt(2.0)));  // turned by 45 degrees
  for (const Eigen::Vector3i& triangle : mesh.triangles) CHECK(triangle.maxCoeff() < 24);
  // The record names both files with their hashes.
  REQUIRE(loaded.record["parts"].size() == 3);
  CHECK(loaded.record["parts"][0]["fnv1a"] == FileContentHash(folder / "body.obj"));
  CHECK(loaded.record["parts"][0]["units"] == "mm");
  CHECK(loaded.record["parts"][1]["units"] == "m");
  CHECK(loaded.record["parts"][1]["file"] == (folder / "prop.obj").string());
}

TEST_CASE("A BOP models folder is read in millimetres by obj_id", "[asset_spec]") {
  testing::TemporaryDirectory folder;
  const fs::path models = folder / "ycbv" / "models";
  fs::create_directories(models);
  const Mesh can = testing::PrismMesh(24, 0.033, 0.101);  // metres
  WritePly(can, ModelPath(models, 4));
  WriteModelsInfo({{4, ComputeModelInfo(can)}}, models);
  // The models folder itself, or the dataset folder holding it.
  for (const std::string folder_key : {"ycbv/models", "ycbv"}) {
    INFO(folder_key);
    const AssetSpec spec = Parse(R"({"bop_models": ")" + folder_key + R"(", "obj_id": 4})", folder.path());
    const LoadedAssetMesh loaded = LoadAssetSpec(spec);
    const Eigen::AlignedBox3d box = BoundingBox(loaded.mesh.vertices);
    CHECK(box.sizes().z() == Approx(0.101).epsilon(1e-6));
    CHECK(box.max().x() == Approx(0.033).epsilon(1e-6));
    CHECK(loaded.record["obj_id"] == 4);
    CHECK(loaded.record["parts"][0]["units"] == "mm");
    CHECK(loaded.record["parts"][0]["file"] == ModelPath(models, 4).string());
  }
  CHECK_THAT(ErrorOf(R"({"bop_models": "ycbv", "obj_id": 7})", folder.path()),
             Catch::Contains("obj_id") && Catch::Contains("models_info.json (4)"));
  CHECK_THAT(ErrorOf(R"({"bop_models": "elsewhere", "obj_id": 4})", folder.path()),
             Catch::Contains("bop_models") && Catch::Contains("models_info.json"));
  CHECK_THAT(ErrorOf(R"({"bop_models": "ycbv"})", folder.path()), Catch::Contains("obj_id"));
}

TEST_CASE("FNV-1a content hashes match the published test vectors", "[asset_spec]") {
  CHECK(Fnv1a64Hex("") == "cbf29ce484222325");
  CHECK(Fnv1a64Hex("a") == "af63dc4c8601ec8c");
  CHECK(Fnv1a64Hex("foobar") == "85944171f73967e8");
}

}  // namespace
}  // namespace rrbench
