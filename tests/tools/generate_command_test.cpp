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

}  // namespace
}  // namespace rrbench
