#include "dataset/generator/benchmark_generator.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "dataset/bop/benchmark_info.h"
#include "dataset/engine/generator.h"
#include "dataset/core/input_error.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/scenarios/scenario_builder.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

const fs::path kTinyPreset = fs::path(RRBENCH_TEST_DATA_DIR) / "scenes" / "tiny.json";

// Every file below `root`, by relative path, with its bytes.
std::map<std::string, std::string> FolderBytes(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream stream(entry.path(), std::ios::binary);
    files[fs::relative(entry.path(), root).string()] = std::string((std::istreambuf_iterator<char>(stream)), {});
  }
  return files;
}

TEST_CASE("An object passing behind a wall gives exactly the expected event", "[benchmark_generator]") {
  // A 0.3 m box 3 m in front of the camera moves 0.1 m per frame from x = -1.45 to 1.45 behind
  // a wall 2 m away that covers |x / z| <= 0.15. Visible share of the box's silhouette:
  // frame 10 (x = -0.45) 0.5, frame 11 0.17 (between lost and visible), frames 12-17 none,
  // frame 18 0.17, frame 19 0.5: last visible 10, reappears 19, a full occlusion.
  SceneDescription description;
  description.meshes = {MakeBox(Eigen::Vector3d(0.3, 0.3, 0.3)), MakeBox(Eigen::Vector3d(0.6, 3.0, 0.05))};
  description.mesh_names = {"box", "wall"};
  SceneObject box;
  box.mesh = 0;
  box.obj_id = 1;
  for (int f = 0; f < 30; ++f) box.world_from_obj.push_back(Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1.45 + 0.1 * f, 0, 3)));
  SceneObject wall;
  wall.mesh = 1;
  wall.obj_id = 0;
  wall.world_from_obj = {Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 2))};
  description.objects = {box, wall};
  description.intrinsics.fx = description.intrinsics.fy = 300.0;
  description.intrinsics.width = 400;
  description.intrinsics.height = 120;
  description.intrinsics.cx = 199.5;
  description.intrinsics.cy = 59.5;
  description.world_from_cam.assign(30, Rigid3d());
  testing::TemporaryDirectory temporary;
  REQUIRE(GenerateScene(description, temporary / "000001").complete);
  int next_episode = 0, next_event = 0;
  const SceneEpisodes episodes = AnnotateScene(temporary / "000001", EventAnnotationOptions(), next_episode, next_event);
  REQUIRE(episodes.episodes.size() == 1);
  CHECK(episodes.episodes[0].first_image == 0);
  CHECK(episodes.episodes[0].last_image == 29);
  REQUIRE(episodes.events.size() == 1);
  CHECK(episodes.events[0].last_visible_image == 10);
  CHECK(episodes.events[0].reappear_image == 19);
  CHECK(episodes.events[0].kind == EventKind::kFullOcclusion);
  CHECK(next_event == 1);
}

TEST_CASE("Benchmark generation gives the same bytes for the same seed, whatever the jobs", "[benchmark_generator]") {
  const Preset preset = ReadPreset(kTinyPreset);
  testing::TemporaryDirectory temporary;
  GenerateOptions one_job;
  const BenchmarkInfo info = GenerateBenchmark(preset, temporary / "a", one_job);
  GenerateOptions two_jobs;
  two_jobs.jobs = 2;
  GenerateBenchmark(preset, temporary / "b", two_jobs);
  const auto a = FolderBytes(temporary / "a"), b = FolderBytes(temporary / "b");
  CHECK(a.size() > 40);
  CHECK(a == b);
  REQUIRE(info.families.size() == 3);
  CHECK(info.families[0].name == "dingo");
  CHECK(info.families[0].scene_ids == std::vector<int>{1});
  CHECK(info.families[2].scene_ids == std::vector<int>{3});
  CHECK(a.count("models/models_info.json") == 1);
  CHECK(a.count("dingo/000001/episodes.json") == 1);
  CHECK(a.count("drone/000003/contact_sheet.png") == 1);
  CHECK(ReadBenchmarkInfo(temporary / "a").preset == "tiny");

  SECTION("a rerun in the same folder resumes and changes nothing") {
    GenerateBenchmark(preset, temporary / "a", one_job);
    CHECK(FolderBytes(temporary / "a") == a);
  }
  SECTION("another seed gives other images") {
    GenerateOptions other;
    other.seed = 12;
    GenerateBenchmark(preset, temporary / "c", other);
    CHECK(FolderBytes(temporary / "c").at("franka/000002/rgb/000000.png") != a.at("franka/000002/rgb/000000.png"));
  }
  SECTION("a video's variant draws that video anew and leaves the others") {
    Preset varied = preset;
    varied.families[1].videos.at(0).variant = 1;
    GenerateBenchmark(varied, temporary / "d", one_job);
    const auto d = FolderBytes(temporary / "d");
    CHECK(d.at("franka/000002/rgb/000000.png") != a.at("franka/000002/rgb/000000.png"));
    CHECK(d.at("dingo/000001/rgb/000000.png") == a.at("dingo/000001/rgb/000000.png"));
  }
}

TEST_CASE("The mini preset is byte-identical across two runs", "[benchmark_generator][mini]") {
  const Preset mini = ReadPreset(ResolvePresetPath("mini"));
  testing::TemporaryDirectory temporary;
  GenerateOptions one_job, two_jobs;
  two_jobs.jobs = 2;
  const BenchmarkInfo info = GenerateBenchmark(mini, temporary / "first", one_job);
  GenerateBenchmark(mini, temporary / "second", two_jobs);
  const auto first = FolderBytes(temporary / "first"), second = FolderBytes(temporary / "second");
  CHECK(first.size() > 1000);
  CHECK(first == second);
  int episodes = 0;
  for (const FamilyInfo& family : info.families) episodes += family.episodes;
  CHECK(episodes == 6);  // every object of the mini preset becomes well visible
  for (const FamilyInfo& family : info.families) {
    INFO(family.name);
    // Events, so that the demo's recovery table says something; the 120-frame Franka video has
    // none yet (no 120-259-frame Franka video tried on seed 1 had one).
    if (family.name != "franka") CHECK(family.events >= 1);
    CHECK(family.extra.contains("motion_profile"));
  }
}

TEST_CASE("Generation refuses a folder that holds something else", "[benchmark_generator]") {
  const Preset preset = ReadPreset(kTinyPreset);
  testing::TemporaryDirectory temporary;
  fs::create_directories(temporary / "mine");
  std::ofstream(temporary / "mine" / "thesis.tex") << "precious";
  CHECK_THROWS_WITH(GenerateBenchmark(preset, temporary / "mine", GenerateOptions()),
                    Catch::Contains("mine") && Catch::Contains("empty folder"));
  CHECK(fs::exists(temporary / "mine" / "thesis.tex"));
  CHECK_FALSE(fs::exists(temporary / "mine" / "benchmark.json"));
  GenerateOptions other_seed;
  fs::create_directories(temporary / "done");
  GenerateBenchmark(preset, temporary / "done", GenerateOptions());
  other_seed.seed = 99;
  CHECK_THROWS_WITH(GenerateBenchmark(preset, temporary / "done", other_seed), Catch::Contains("seed 99"));
}

}  // namespace
}  // namespace rrbench
