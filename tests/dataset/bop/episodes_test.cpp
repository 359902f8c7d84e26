#include "dataset/bop/episodes.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dataset/bop/benchmark_info.h"
#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

SceneEpisodes MakeEpisodes() {
  SceneEpisodes episodes;
  episodes.episodes = {{0, 3, 0, 5, 400}, {1, 4, 1, 0, 399}};
  LostReappearEvent event;
  event.event_id = 0;
  event.obj_id = 3;
  event.gt_index = 0;
  event.episode_id = 0;
  event.last_visible_image = 100;
  event.reappear_image = 131;
  event.kind = EventKind::kOutOfView;
  episodes.events.push_back(event);
  event.event_id = 1;
  event.obj_id = 4;
  event.gt_index = 1;
  event.episode_id = 1;
  event.kind = EventKind::kPartialOcclusion;
  episodes.events.push_back(event);
  return episodes;
}

TEST_CASE("episodes.json round trips", "[episodes]") {
  testing::TemporaryDirectory temporary;
  const SceneEpisodes episodes = MakeEpisodes();
  WriteSceneEpisodes(episodes, temporary.path());
  const SceneEpisodes back = ReadSceneEpisodes(temporary.path());
  REQUIRE(back.episodes.size() == 2);
  CHECK(back.episodes[1].obj_id == 4);
  CHECK(back.episodes[1].gt_index == 1);
  CHECK(back.episodes[0].first_image == 5);
  CHECK(back.episodes[0].last_image == 400);
  REQUIRE(back.events.size() == 2);
  CHECK(back.events[0].kind == EventKind::kOutOfView);
  CHECK(back.events[1].kind == EventKind::kPartialOcclusion);
  CHECK(back.events[0].reappear_image == 131);
}

TEST_CASE("A broken episodes.json names the key path", "[episodes]") {
  testing::TemporaryDirectory temporary;
  WriteSceneEpisodes(MakeEpisodes(), temporary.path());
  const fs::path path = temporary.path() / "episodes.json";
  nlohmann::json document = nlohmann::json::parse(std::ifstream(path));
  auto expect_error = [&](const nlohmann::json& broken, const std::string& fragment) {
    std::ofstream(path, std::ios::trunc) << broken.dump();
    CHECK_THROWS_WITH(ReadSceneEpisodes(temporary.path()),
                      Catch::Contains("episodes.json") && Catch::Contains(fragment));
  };
  nlohmann::json broken = document;
  broken["events"][0]["kind"] = "vanished";
  expect_error(broken, "events[0].kind");
  broken = document;
  broken["episodes"][1]["colour"] = "red";
  expect_error(broken, "episodes[1].colour");
  broken = document;
  broken["events"][1]["reappear_image"] = 50;
  expect_error(broken, "events[1].reappear_image");
  broken = document;
  broken["events"][0]["episode_id"] = 9;
  expect_error(broken, "events[0].episode_id");
  broken = document;
  broken["episodes"][0].erase("obj_id");
  expect_error(broken, "episodes[0].obj_id");
}

TEST_CASE("benchmark.json round trips and keeps unknown fields", "[benchmark_info]") {
  testing::TemporaryDirectory temporary;
  BenchmarkInfo info;
  info.preset = "mini";
  info.seed = 18446744073709551557ULL;
  info.generator_version = "0.1.0";
  FamilyInfo family;
  family.name = "drone";
  family.scene_ids = {1, 2};
  family.obj_ids = {9, 10};
  family.videos = 2;
  family.episodes = 2;
  family.events = 7;
  family.sensor = {{"model", "tof"}};
  family.extra = {{"frames", 1800}};
  info.families.push_back(family);
  info.objects[9] = {"quad1", "drone"};
  info.extra = {{"statistics", {{"total_frames", 1800}}}};
  WriteBenchmarkInfo(info, temporary.path());
  const BenchmarkInfo back = ReadBenchmarkInfo(temporary.path());
  CHECK(back.preset == "mini");
  CHECK(back.seed == info.seed);
  REQUIRE(back.families.size() == 1);
  CHECK(back.families[0].scene_ids == family.scene_ids);
  CHECK(back.families[0].events == 7);
  CHECK(back.families[0].sensor == family.sensor);
  CHECK(back.families[0].extra == family.extra);
  CHECK(back.objects.at(9).name == "quad1");
  CHECK(back.extra == info.extra);
}

// Issue 16 (docs/fuzzing.md): the object-id keys were read with std::stoi, which took " 1" and
// "+1" as object 1.
TEST_CASE("benchmark.json object ids are decimal digits only", "[benchmark_info]") {
  testing::TemporaryDirectory temporary;
  BenchmarkInfo info;
  info.preset = "mini";
  info.objects[1] = {"quad1", "drone"};
  WriteBenchmarkInfo(info, temporary.path());
  const fs::path file = temporary.path() / "benchmark.json";
  const nlohmann::json written = nlohmann::json::parse(ReadFileToString(file));
  for (const std::string key : {" 1", "+1", "1x", "0", "99999999999"}) {
    INFO('"' << key << '"');
    nlohmann::json document = written;
    document["objects"][key] = document["objects"]["1"];
    document["objects"].erase("1");
    WriteFileAtomically(file, document.dump());
    CHECK_THROWS_WITH(ReadBenchmarkInfo(temporary.path()),
                      Catch::Contains("benchmark.json") && Catch::Contains("expected a positive integer obj_id as key"));
  }
}

}  // namespace
}  // namespace rrbench
