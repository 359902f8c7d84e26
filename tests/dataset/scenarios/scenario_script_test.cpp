#include "dataset/scenarios/scenario_script.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "dataset/core/input_error.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(RRBENCH_TEST_DATA_DIR) / ".." / ".." / "scenes";

std::string ErrorOf(const std::string& script_text) {
  testing::TemporaryDirectory temporary;
  const fs::path path = temporary / "script.json";
  std::ofstream(path) << script_text;
  try {
    ReadScenarioScript(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("The shipped presets and scripts read", "[scenario_script]") {
  const Preset full = ReadPreset(kScenes / "full.json");
  CHECK(full.name == "full");
  REQUIRE(full.families.size() == 3);
  size_t videos = 0;
  for (const PresetFamily& family : full.families) videos += family.videos.size();
  CHECK(videos == 22);  // the paper's Table I
  const Preset mini = ReadPreset(kScenes / "mini.json");
  CHECK(mini.families.size() == 3);
  // dev: the full preset's families, objects and layouts under another seed.
  const Preset dev = ReadPreset(ResolvePresetPath("dev"));
  CHECK(dev.name == "dev");
  CHECK(dev.seed != full.seed);
  REQUIRE(dev.families.size() == full.families.size());
  for (size_t f = 0; f < full.families.size(); ++f) {
    CHECK(dev.families[f].script.family == full.families[f].script.family);
    CHECK(dev.families[f].script.source.filename() == full.families[f].script.source.filename());
    REQUIRE(dev.families[f].videos.size() == full.families[f].videos.size());
    for (size_t v = 0; v < full.families[f].videos.size(); ++v) {
      CHECK(dev.families[f].videos[v].objects == full.families[f].videos[v].objects);
      CHECK(dev.families[f].videos[v].layout == full.families[f].videos[v].layout);
      CHECK(dev.families[f].videos[v].frames == full.families[f].videos[v].frames);
    }
  }
  const ScenarioScript drone = ReadScenarioScript(kScenes / "drone" / "gates.json");
  CHECK(drone.drone.limits.max_speed == 7.0);
  CHECK(drone.drone.limits.max_acceleration == 15.0);
  CHECK(drone.sensor.name() == "stereo");
}

TEST_CASE("A broken scenario script names the file and the key path", "[scenario_script]") {
  CHECK_THAT(ErrorOf(R"({"family": "drone", "drone": {"max_sped": 7}})"),
             Catch::Contains("script.json") && Catch::Contains("drone.max_sped") && Catch::Contains("unknown key"));
  CHECK_THAT(ErrorOf(R"({"family": "drone", "drone": {"max_speed": -7}})"),
             Catch::Contains("drone.max_speed") && Catch::Contains("positive"));
  CHECK_THAT(ErrorOf(R"({"family": "drone", "drone": {"gates": []}})"), Catch::Contains("drone.gates"));
  CHECK_THAT(ErrorOf(R"({"family": "drone", "drone": {"gates": [0, 0]}})"),
             Catch::Contains("drone.gates") && Catch::Contains("at least one gate"));
  CHECK_THAT(ErrorOf(R"({"family": "drone", "drone": {"layouts": ["spiral"]}})"), Catch::Contains("drone.layouts[0]"));
  CHECK_THAT(ErrorOf(R"({"family": "franka", "dingo": {}})"), Catch::Contains("dingo"));
  CHECK_THAT(ErrorOf(R"({"family": "submarine"})"), Catch::Contains("family"));
  CHECK_THAT(ErrorOf(R"({"family": "dingo", "dingo": {"robots": 9}})"), Catch::Contains("dingo") && Catch::Contains("robots"));
  CHECK_THAT(ErrorOf(R"({"family": "dingo", "sensor": {"type": "lidar"}})"), Catch::Contains("sensor.type"));
  CHECK_THAT(ErrorOf(R"({"family": "dingo", "camera": {"vertical_fov_deg": 0}})"), Catch::Contains("camera.vertical_fov_deg"));
  CHECK_THAT(ErrorOf(R"({"family": "franka", "assets": {"cracker_box": {"mesh": "nowhere/cracker.obj"}}})"),
             Catch::Contains("assets.cracker_box.mesh") && Catch::Contains("missing"));
  CHECK_THAT(ErrorOf(R"({"family": "franka", "annotation": {"lost_below": 0.5, "visible_above": 0.2}})"),
             Catch::Contains("lost_below"));
  CHECK(ErrorOf(R"({"family": "franka"})").empty());
}

TEST_CASE("A preset naming a missing script or an unknown video key is refused", "[scenario_script]") {
  testing::TemporaryDirectory temporary;
  std::ofstream(temporary / "preset.json") << R"({"preset": "p", "seed": 1, "families": [{"script": "gone.json", "videos": 1}]})";
  CHECK_THROWS_WITH(ReadPreset(temporary / "preset.json"), Catch::Contains("families[0].script") && Catch::Contains("missing"));
  std::ofstream(temporary / "ok.json") << R"({"family": "dingo"})";
  std::ofstream(temporary / "preset.json", std::ios::trunc)
      << R"({"preset": "p", "seed": 1, "families": [{"script": "ok.json", "videos": [{"colour": "red"}]}]})";
  CHECK_THROWS_WITH(ReadPreset(temporary / "preset.json"), Catch::Contains("families[0].videos[0].colour"));
  std::ofstream(temporary / "preset.json", std::ios::trunc)
      << R"({"preset": "p", "seed": 1, "families": [{"script": "ok.json", "videos": [{"variant": 3}]}]})";
  CHECK(ReadPreset(temporary / "preset.json").families.at(0).videos.at(0).variant == 3);
  std::ofstream(temporary / "preset.json", std::ios::trunc)
      << R"({"preset": "p", "seed": 1, "families": [{"script": "ok.json", "videos": [{"variant": -1}]}]})";
  CHECK_THROWS_WITH(ReadPreset(temporary / "preset.json"), Catch::Contains("families[0].videos[0].variant"));
}

// Issue 16 (docs/fuzzing.md): a video count was taken as it was, so "videos": 2147483647 made
// ReadPreset allocate that many video specs (std::bad_alloc or an out-of-memory, not an
// InputError). Scene folders have six-digit ids: at most 999999 videos in all.
TEST_CASE("A preset asking for more videos than scene ids exist is refused", "[scenario_script]") {
  testing::TemporaryDirectory temporary;
  std::ofstream(temporary / "dingo.json") << R"({"family": "dingo"})";
  std::ofstream(temporary / "drone.json") << R"({"family": "drone"})";
  auto read = [&](const std::string& families) {
    std::ofstream(temporary / "preset.json", std::ios::trunc) << R"({"preset": "p", "seed": 1, "families": )" << families << "}";
    return ReadPreset(temporary / "preset.json");
  };
  CHECK_THROWS_WITH(read(R"([{"script": "dingo.json", "videos": 2147483647}])"),
                    Catch::Contains("families[0].videos") && Catch::Contains("at most 999999"));
  CHECK_THROWS_WITH(read(R"([{"script": "dingo.json", "videos": 600000}, {"script": "drone.json", "videos": 400000}])"),
                    Catch::Contains("families[1].videos") && Catch::Contains("at most 999999"));
  CHECK(read(R"([{"script": "dingo.json", "videos": 3}, {"script": "drone.json", "videos": 2}])").families.at(1).videos.size() == 2);
}

// Issue 16 (docs/fuzzing.md): "frames": 2147483647 was accepted and the generator then allocated
// per frame; the readers now stop at 100000 frames per video, naming the field.
TEST_CASE("A script or preset asking for more frames per video than a generator run needs is refused", "[scenario_script]") {
  for (const char* family : {"franka", "dingo"}) {
    const std::string head = std::string(R"({"family": ")") + family + R"(", ")" + family + R"(": {"frames": )";
    CHECK_THAT(ErrorOf(head + "2147483647}}"),
               Catch::Contains(std::string(family) + ".frames") && Catch::Contains("2 to 100000 frames"));
    CHECK_THAT(ErrorOf(head + "100001}}"), Catch::Contains("2 to 100000 frames"));
    CHECK_THAT(ErrorOf(head + "1}}"), Catch::Contains("2 to 100000 frames"));
    CHECK(ErrorOf(head + "100000}}").empty());
  }
  CHECK_THAT(ErrorOf(R"({"family": "drone", "drone": {"frames": [800, 2147483647]}})"),
             Catch::Contains("drone.frames[1]") && Catch::Contains("2 to 100000 frames"));
  CHECK(ErrorOf(R"({"family": "drone", "drone": {"frames": [2, 100000]}})").empty());

  testing::TemporaryDirectory temporary;
  std::ofstream(temporary / "dingo.json") << R"({"family": "dingo"})";
  auto read = [&](const std::string& videos) {
    std::ofstream(temporary / "preset.json", std::ios::trunc)
        << R"({"preset": "p", "seed": 1, "families": [{"script": "dingo.json", "videos": )" << videos << "}]}";
    return ReadPreset(temporary / "preset.json");
  };
  CHECK_THROWS_WITH(read(R"([{"frames": 30}, {"frames": 2147483647}])"),
                    Catch::Contains("families[0].videos[1].frames") && Catch::Contains("2 to 100000 frames"));
  CHECK(read(R"([{"frames": 100000}])").families.at(0).videos.at(0).frames == 100000);
}

}  // namespace
}  // namespace rrbench
