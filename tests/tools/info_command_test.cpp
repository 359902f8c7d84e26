#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/bop/results_io.h"
#include "support/run_command.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

// A scene folder with 3 frames of objects 2 and 3, images and an episodes.json.
void WriteScene(const fs::path& scene_dir) {
  BopScene scene;
  for (int image_id = 0; image_id < 3; ++image_id) {
    CameraInfo camera;
    camera.intrinsics = Intrinsics::FromK((Eigen::Matrix3d() << 40, 0, 15.5, 0, 40, 11.5, 0, 0, 1).finished(), 32, 24);
    scene.cameras[image_id] = camera;
    for (int obj_id : {2, 3}) {
      GtPose pose;
      pose.obj_id = obj_id;
      pose.cam_from_obj.translation = Eigen::Vector3d(0.01 * obj_id, 0, 1.0);
      scene.gt[image_id].push_back(pose);
    }
    WriteRgb(scene_dir, image_id, cv::Mat(24, 32, CV_8UC3, cv::Scalar(10, 20, 30)));
    WriteDepth(scene_dir, image_id, cv::Mat(24, 32, CV_32F, cv::Scalar(1.0f)), 1.0);
  }
  WriteBopSceneJson(scene, scene_dir);
  SceneEpisodes episodes;
  episodes.episodes = {{0, 2, 0, 0, 2}, {1, 3, 1, 0, 2}};
  LostReappearEvent event;
  event.obj_id = 3;
  event.gt_index = 1;
  event.episode_id = 1;
  event.last_visible_image = 0;
  event.reappear_image = 2;
  event.kind = EventKind::kFullOcclusion;
  episodes.events.push_back(event);
  WriteSceneEpisodes(episodes, scene_dir);
}

TEST_CASE("info describes a scene folder in Markdown and JSON", "[info]") {
  testing::TemporaryDirectory temporary;
  const fs::path scene_dir = temporary.path() / "000004";
  WriteScene(scene_dir);
  const auto markdown = RunRrbench("info " + Quote(scene_dir));
  REQUIRE(markdown.exit_code == 0);
  CHECK_THAT(markdown.out, Catch::Contains("| frames | 3 |") && Catch::Contains("full_occlusion 1"));
  const auto json = RunRrbench("info --json " + Quote(scene_dir));
  REQUIRE(json.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(json.out);
  CHECK(summary["kind"] == "scene");
  CHECK(summary["frames"] == 3);
  CHECK(summary["episodes"] == 2);
  CHECK(summary["events"] == 1);
  CHECK(summary["objects"].size() == 2);
  CHECK(summary["images"]["rgb"] == 3);
}

TEST_CASE("info prints a benchmark's Table I counted from its scene folders", "[info]") {
  testing::TemporaryDirectory temporary;
  WriteScene(temporary.path() / "dingo" / "000001");
  WriteScene(temporary.path() / "dingo" / "000002");
  BenchmarkInfo info;
  info.preset = "test";
  info.generator_version = "0";
  FamilyInfo family;
  family.name = "dingo";
  family.scene_ids = {1, 2};
  info.families.push_back(family);
  WriteBenchmarkInfo(info, temporary.path());
  const auto output = RunRrbench("info --json " + Quote(temporary.path()));
  REQUIRE(output.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(output.out);
  CHECK(summary["kind"] == "benchmark");
  CHECK(summary["families"][0]["videos"] == 2);
  CHECK(summary["families"][0]["episodes"] == 4);
  CHECK(summary["families"][0]["events"] == 2);
  CHECK(summary["total"]["objects"] == 2);
  const auto markdown = RunRrbench("info " + Quote(temporary.path()));
  CHECK_THAT(markdown.out, Catch::Contains("| dingo | 2 | 2 | 4 | 2 |"));
  // The motion profile, computed from the scene folders (this benchmark.json has none); the
  // objects stand still and the scenes have no scene_gt_info.json.
  REQUIRE(summary.contains("motion_profile"));
  CHECK(summary["motion_profile"]["dingo"]["rotation_deg"]["count"] == 8);  // 4 episodes x 2 pairs
  CHECK(summary["motion_profile"]["dingo"]["translation_m"]["max"] == 0.0);
  CHECK(summary["motion_profile"]["dingo"]["episodes"].size() == 4);
  CHECK_THAT(markdown.out, Catch::Contains("## Motion profile"));
}

TEST_CASE("info summarises results files", "[info]") {
  testing::TemporaryDirectory temporary;
  std::vector<FrameResult> results(4);
  for (int i = 0; i < 4; ++i) {
    results[i].scene_id = 1;
    results[i].im_id = i;
    results[i].obj_id = 2;
    results[i].time_s = 0.02;
    if (i != 1) results[i].cam_from_obj = Rigid3d();
  }
  WriteResultsJsonl(results, temporary.path() / "poseonly.jsonl");
  WriteBopResultsCsv(results, temporary.path() / "poseonly_bench-test.csv");
  const auto output = RunRrbench("info --json " + Quote(temporary.path()));
  REQUIRE(output.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(output.out);
  CHECK(summary["kind"] == "results");
  REQUIRE(summary["files"].size() == 2);
  // Sorted by name: the JSONL (every frame) before the CSV (frames with a pose only).
  CHECK(summary["files"][0]["format"] == "jsonl");
  CHECK(summary["files"][0]["rows"] == 4);
  CHECK(summary["files"][0]["with_pose"] == 3);
  CHECK(summary["files"][0]["fps"].get<double>() == Approx(50.0));
  CHECK(summary["files"][1]["rows"] == 3);
}

TEST_CASE("info reports projected near-rotations and BOP's average time per image (over images)", "[info][bop]") {
  // tests/data/results/README.md: 4 rows in 3 images, 3 near-rotations.
  const auto output = RunRrbench("info --json " + Quote(RRBENCH_TEST_DATA_DIR "/results/near_rotations_lmo-test.csv"));
  REQUIRE(output.exit_code == 0);
  const nlohmann::json file = nlohmann::json::parse(output.out)["files"][0];
  CHECK(file["rows"] == 4);
  CHECK(file["rotations_projected"] == 3);
  CHECK(file["bop_average_time_per_image_s"].get<double>() == Approx(0.15));  // (0.25 + 0.1 + 0.1) / 3
  CHECK(file["mean_time_ms"].get<double>() == Approx(175.0));                  // over rows
  const auto markdown = RunRrbench("info " + Quote(RRBENCH_TEST_DATA_DIR "/results/near_rotations_lmo-test.csv"));
  CHECK_THAT(markdown.out, Catch::Contains("rotations projected") && Catch::Contains("BOP s/image"));
}

void Overwrite(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::trunc) << text; }

void RequireOneLineError(const testing::CommandOutput& output, const std::string& file, const std::string& field) {
  INFO("stderr: " << output.err);
  CHECK(output.exit_code == 2);
  CHECK(output.out.empty());
  REQUIRE(!output.err.empty());
  CHECK(output.err.find('\n') == output.err.size() - 1);
  CHECK_THAT(output.err, Catch::Contains(file) && Catch::Contains(field));
}

TEST_CASE("info on a broken scene folder prints one line and exits with code 2", "[info]") {
  testing::TemporaryDirectory temporary;
  const fs::path scene_dir = temporary.path() / "000004";
  WriteScene(scene_dir);
  nlohmann::json gt = nlohmann::json::parse(std::ifstream(scene_dir / "scene_gt.json"));
  SECTION("missing scene_gt.json") {
    fs::remove(scene_dir / "scene_gt.json");
    RequireOneLineError(RunRrbench("info " + Quote(scene_dir)), "scene_gt.json", "missing");
  }
  SECTION("malformed JSON") {
    Overwrite(scene_dir / "scene_gt.json", "{\"0\": [");
    RequireOneLineError(RunRrbench("info " + Quote(scene_dir)), "scene_gt.json", "valid JSON");
  }
  SECTION("a gt entry without cam_t_m2c") {
    gt["1"][0].erase("cam_t_m2c");
    Overwrite(scene_dir / "scene_gt.json", gt.dump());
    RequireOneLineError(RunRrbench("info " + Quote(scene_dir)), "scene_gt.json", "1[0].cam_t_m2c");
  }
  SECTION("a rotation that is not orthonormal") {
    gt["2"][1]["cam_R_m2c"] = {1, 0, 0, 0, 1, 0, 0, 0, 1.1};
    Overwrite(scene_dir / "scene_gt.json", gt.dump());
    RequireOneLineError(RunRrbench("info " + Quote(scene_dir)), "scene_gt.json", "2[1].cam_R_m2c");
  }
  SECTION("an episodes.json with an unknown event kind") {
    nlohmann::json episodes = nlohmann::json::parse(std::ifstream(scene_dir / "episodes.json"));
    episodes["events"][0]["kind"] = "teleported";
    Overwrite(scene_dir / "episodes.json", episodes.dump());
    RequireOneLineError(RunRrbench("info " + Quote(scene_dir)), "episodes.json", "events[0].kind");
  }
  SECTION("a path that does not exist") {
    RequireOneLineError(RunRrbench("info " + Quote(temporary.path() / "nothing")), "nothing", "missing");
  }
}

TEST_CASE("Bad command lines exit with code 2 and --help exits with 0", "[cli]") {
  CHECK(RunRrbench("--help").exit_code == 0);
  CHECK(RunRrbench("info --help").exit_code == 0);
  const auto unknown = RunRrbench("frobnicate");
  CHECK(unknown.exit_code == 2);
  CHECK_FALSE(unknown.err.empty());
  CHECK(RunRrbench("info").exit_code == 2);
}

}  // namespace
}  // namespace rrbench
