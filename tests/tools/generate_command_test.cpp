#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_command.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

const fs::path kTinyPreset = fs::path(RRBENCH_TEST_DATA_DIR) / "scenes" / "tiny.json";

TEST_CASE("generate makes a benchmark that info describes", "[generate]") {
  testing::TemporaryDirectory temporary;
  const auto generated = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --out " + Quote(temporary / "bench"));
  INFO(generated.err);
  REQUIRE(generated.exit_code == 0);
  CHECK_THAT(generated.err, Catch::Contains("generated 3 videos"));
  const auto info = RunRrbench("info --json " + Quote(temporary / "bench"));
  REQUIRE(info.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(info.out);
  CHECK(summary["kind"] == "benchmark");
  CHECK(summary["total"]["videos"] == 3);
  CHECK(summary["families"][1]["family"] == "franka");
  CHECK(summary["models"].size() == 5);

  // A model that no longer reads is an error naming the file, exit code 2.
  std::ofstream(temporary / "bench" / "models" / "obj_000003.ply", std::ios::trunc) << "ply\nformat binary_little_endian 1.0\n";
  const auto broken = RunRrbench("info " + Quote(temporary / "bench"));
  CHECK(broken.exit_code == 2);
  CHECK_THAT(broken.err, Catch::Contains("obj_000003.ply"));
  CHECK(std::count(broken.err.begin(), broken.err.end(), '\n') == 1);
}

TEST_CASE("generate refuses bad scripts and occupied folders with one line and exit code 2", "[generate]") {
  testing::TemporaryDirectory temporary;
  fs::copy(kTinyPreset.parent_path(), temporary / "scenes");
  std::ofstream(temporary / "scenes" / "tiny_drone.json", std::ios::trunc)
      << R"({"family": "drone", "drone": {"frames": [5, 5], "max_speed": -3}})";
  const auto bad = RunRrbench("generate --preset " + Quote(temporary / "scenes" / "tiny.json") + " --out " + Quote(temporary / "out"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("tiny_drone.json") && Catch::Contains("drone.max_speed"));
  CHECK(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(temporary / "out"));

  fs::create_directories(temporary / "occupied");
  std::ofstream(temporary / "occupied" / "notes.txt") << "mine";
  const auto occupied = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --out " + Quote(temporary / "occupied"));
  CHECK(occupied.exit_code == 2);
  CHECK_THAT(occupied.err, Catch::Contains("occupied") && Catch::Contains("empty folder"));
  CHECK(RunRrbench("generate --preset nonexistent.json --out " + Quote(temporary / "x")).exit_code == 2);
  CHECK(RunRrbench("generate --help").exit_code == 0);

  // An --assets folder that is missing, or whose files replace no asset, is not ignored.
  const auto missing = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --out " + Quote(temporary / "a") +
                                  " --assets " + Quote(temporary / "no_meshes_here"));
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Contains("no_meshes_here") && Catch::Contains("--assets"));
  CHECK(std::count(missing.err.begin(), missing.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(temporary / "a"));
  fs::create_directories(temporary / "meshes");
  std::ofstream(temporary / "meshes" / "CrackerBox.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const auto unused = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --out " + Quote(temporary / "b") +
                                 " --assets " + Quote(temporary / "meshes"));
  CHECK(unused.exit_code == 2);
  CHECK_THAT(unused.err, Catch::Contains("meshes") && Catch::Contains("none of its files"));
  CHECK_FALSE(fs::exists(temporary / "b"));
}

// An OBJ box of `size` (file units) centred in x and y, standing on z = 0.
void WriteBoxObj(const fs::path& path, double x, double y, double z) {
  std::ofstream obj(path);
  for (int i = 0; i < 8; ++i) {
    obj << "v " << ((i & 1) ? 0.5 : -0.5) * x << " " << ((i & 2) ? 0.5 : -0.5) * y << " " << ((i & 4) ? z : 0.0) << "\n";
  }
  obj << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
}

TEST_CASE("generate records every asset's source and refuses implausible or ignored ones", "[generate][assets]") {
  testing::TemporaryDirectory temporary;
  fs::create_directories(temporary / "meshes");
  // A drone in millimetres without its units: 574 m across, one line, exit code 2, nothing written.
  WriteBoxObj(temporary / "meshes" / "quad2.obj", 400, 400, 100);
  const auto huge = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --out " + Quote(temporary / "huge") +
                               " --assets " + Quote(temporary / "meshes"));
  CHECK(huge.exit_code == 2);
  CHECK_THAT(huge.err, Catch::Contains("quad2") && Catch::Contains("574") && Catch::Contains("units"));
  CHECK(std::count(huge.err.begin(), huge.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(temporary / "huge"));
  // A sidecar with a key it does not know.
  std::ofstream(temporary / "meshes" / "quad2.asset.json") << R"({"units": "mm", "upaxis": "+y"})";
  const auto unknown = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --out " + Quote(temporary / "unknown") +
                                  " --assets " + Quote(temporary / "meshes"));
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.err, Catch::Contains("quad2.asset.json") && Catch::Contains("upaxis"));
  CHECK(std::count(unknown.err.begin(), unknown.err.end(), '\n') == 1);
  // With its units the drone is used, and benchmark.json and info say where every asset came from.
  std::ofstream(temporary / "meshes" / "quad2.asset.json", std::ios::trunc) << R"({"units": "mm", "yaw_deg": 90})";
  const auto generated = RunRrbench("generate --preset " + Quote(kTinyPreset) + " --out " + Quote(temporary / "bench") +
                                    " --assets " + Quote(temporary / "meshes"));
  INFO(generated.err);
  REQUIRE(generated.exit_code == 0);
  std::ifstream stream(temporary / "bench" / "benchmark.json");
  const nlohmann::json benchmark = nlohmann::json::parse(stream);
  const nlohmann::json& assets = benchmark.at("assets");
  CHECK(assets.at("sugar_box") == nlohmann::json{{"source", "procedural"}});
  CHECK(assets.at("ring_gate").at("source") == "procedural");
  const nlohmann::json& quad = assets.at("quad2");
  CHECK(quad.at("source") == "files");
  CHECK(quad.at("yaw_deg") == 90.0);
  CHECK(quad.at("origin") == "authored");
  CHECK(quad.at("parts")[0].at("units") == "mm");
  CHECK(quad.at("parts")[0].at("up_axis") == "+z");
  CHECK(quad.at("parts")[0].at("fnv1a").get<std::string>().size() == 16);
  CHECK(quad.at("parts")[0].at("file") == (temporary / "meshes" / "quad2.obj").string());
  const auto info = RunRrbench("info --json " + Quote(temporary / "bench"));
  REQUIRE(info.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(info.out);
  bool listed = false;
  for (const nlohmann::json& row : summary.at("assets")) {
    if (row.at("name") != "quad2") continue;
    listed = true;
    CHECK(row.at("units") == "mm");
    CHECK(row.at("fnv1a") == quad.at("parts")[0].at("fnv1a"));
  }
  CHECK(listed);
  const auto markdown = RunRrbench("info " + Quote(temporary / "bench"));
  CHECK_THAT(markdown.out, Catch::Contains("| quad2 | files |") && Catch::Contains("| sugar_box | procedural |"));

  // A script entry replaces a Panda link, recorded like any other asset.
  fs::copy(kTinyPreset.parent_path(), temporary / "scenes");
  WriteBoxObj(temporary / "scenes" / "link.obj", 0.1, 0.1, 0.2);
  std::ofstream(temporary / "scenes" / "tiny_franka.json", std::ios::trunc)
      << R"({"family": "franka", "camera": {"width": 96, "height": 72, "vertical_fov_deg": 50}, "franka": {"frames": 5},
            "assets": {"panda_link4": {"mesh": "link.obj", "origin": "bbox_center"}}})";
  const auto panda = RunRrbench("generate --preset " + Quote(temporary / "scenes" / "tiny.json") + " --out " +
                                Quote(temporary / "panda") + " --no-contact-sheets");
  INFO(panda.err);
  REQUIRE(panda.exit_code == 0);
  std::ifstream panda_stream(temporary / "panda" / "benchmark.json");
  const nlohmann::json panda_assets = nlohmann::json::parse(panda_stream).at("assets");
  CHECK(panda_assets.at("panda_link4").at("source") == "files");
  CHECK(panda_assets.at("panda_link4").at("parts")[0].at("file") == (temporary / "scenes" / "link.obj").string());
  CHECK(panda_assets.at("panda_link3") == nlohmann::json{{"source", "procedural"}});
  // A Panda name that is no part of it is an error naming the script, the entry and the parts.
  std::ofstream(temporary / "scenes" / "tiny_franka.json", std::ios::trunc)
      << R"({"family": "franka", "camera": {"width": 96, "height": 72, "vertical_fov_deg": 50}, "franka": {"frames": 5},
            "assets": {"panda_link9": {"mesh": "link.obj"}}})";
  const auto typo = RunRrbench("generate --preset " + Quote(temporary / "scenes" / "tiny.json") + " --out " +
                               Quote(temporary / "typo"));
  CHECK(typo.exit_code == 2);
  CHECK_THAT(typo.err, Catch::Contains("tiny_franka.json") && Catch::Contains("panda_link9") &&
                           Catch::Contains("panda_hand") && Catch::Contains("panda_finger"));
  CHECK(std::count(typo.err.begin(), typo.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(temporary / "typo"));
}

}  // namespace
}  // namespace rrbench
