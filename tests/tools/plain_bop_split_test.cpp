// rrbench track and eval on a plain BOP split: the annotation derived from the ground truth.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/bop/results_io.h"
#include "dataset/core/json_io.h"
#include "support/run_command.h"
#include "support/tiny_benchmark.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

// The benchmark without what only rrbench's generator writes.
void StripToPlainBop(const fs::path& bench) {
  fs::remove(bench / "benchmark.json");
  for (const auto& family : fs::directory_iterator(bench)) {
    if (!family.is_directory() || family.path().filename() == "models") continue;
    for (const auto& scene : fs::directory_iterator(family.path())) {
      fs::remove(scene.path() / "episodes.json");
      fs::remove(scene.path() / "scene_gt_info.json");
      fs::remove_all(scene.path() / "mask");
      fs::remove_all(scene.path() / "mask_visib");
    }
  }
}

TEST_CASE("A benchmark stripped to a plain BOP split tracks and evaluates to the same per-object scores",
          "[plain_bop_split]") {
  testing::TemporaryDirectory directory;
  const fs::path annotated = directory.path() / "annotated";
  testing::WriteTinyBenchmark(annotated, 8);
  const fs::path plain = directory.path() / "plain";
  fs::copy(annotated, plain, fs::copy_options::recursive);
  StripToPlainBop(plain);
  REQUIRE_FALSE(fs::exists(plain / "tiny" / "000001" / "scene_gt_info.json"));

  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"type", "poseonly"}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 96}}}}, config);
  std::map<std::string, nlohmann::json> objects;
  for (const fs::path& bench : {annotated, plain}) {
    const std::string name = bench.filename().string();
    const fs::path track_out = directory.path() / ("track_" + name);
    const testing::CommandOutput track = RunRrbench("track --bench " + Quote(bench) + " --tracker poseonly --config " +
                                                    Quote(config) + " --out " + Quote(track_out));
    INFO(track.err);
    REQUIRE(track.exit_code == 0);
    const fs::path eval_out = directory.path() / ("eval_" + name);
    const testing::CommandOutput eval = RunRrbench("eval --bench " + Quote(bench) + " --results " +
                                                   Quote(track_out / "results.jsonl") + " --out " + Quote(eval_out));
    INFO(eval.err);
    REQUIRE(eval.exit_code == 0);
    objects[name] = ReadJsonFile(eval_out / "scores.json").at("objects");
    // The derived annotation is written beside the results, by track and by eval alike.
    CHECK(fs::exists(track_out / "derived" / "benchmark.json") == (bench == plain));
    CHECK(fs::exists(eval_out / "derived" / "benchmark.json") == (bench == plain));
  }
  // The derived episodes equal the annotated ones, and the per-object scores agree.
  const SceneEpisodes expected = ReadSceneEpisodes(annotated / "tiny" / "000001");
  const SceneEpisodes derived = ReadSceneEpisodes(directory.path() / "track_plain" / "derived" / "tiny" / "000001");
  REQUIRE(derived.episodes.size() == expected.episodes.size());
  CHECK(derived.episodes[0].first_image == expected.episodes[0].first_image);
  CHECK(derived.episodes[0].last_image == expected.episodes[0].last_image);
  CHECK(derived.episodes[0].obj_id == 1);
  REQUIRE(objects["plain"].contains("1"));
  for (const char* score : {"add_auc", "adds_auc", "add_ar", "adds_ar", "adds_auc_absolute", "frames"}) {
    INFO(score);
    CHECK(objects["plain"]["1"].at(score) == objects["annotated"]["1"].at(score));
  }
  CHECK(objects["plain"]["1"].at("frames") == 8);
  // The derivation is recorded: the visibility was rendered, the first mask too.
  const BenchmarkInfo info = ReadBenchmarkInfo(directory.path() / "track_plain" / "derived");
  REQUIRE(info.families.size() == 1);
  CHECK(info.families[0].name == "tiny");
  const nlohmann::json scene = info.extra.at("derived").at("scenes").at(0);
  CHECK(scene.at("gt_info_rendered") == 8);
  CHECK(scene.at("masks_rendered") == 1);
  CHECK(scene.at("depth_checked") == true);
}

TEST_CASE("rrbench track names what is missing in a folder that is no benchmark and no BOP split", "[plain_bop_split]") {
  testing::TemporaryDirectory directory;
  fs::create_directories(directory.path() / "empty");
  const testing::CommandOutput run = RunRrbench("track --bench " + Quote(directory.path() / "empty") +
                                                " --tracker poseonly --out " + Quote(directory.path() / "out"));
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("scene_camera.json"));
  // A split whose dataset has no models.
  testing::WriteTinyBenchmark(directory.path() / "bench", 3);
  StripToPlainBop(directory.path() / "bench");
  fs::remove_all(directory.path() / "bench" / "models");
  const testing::CommandOutput no_models = RunRrbench("eval --bench " + Quote(directory.path() / "bench" / "tiny") +
                                                      " --results " + Quote(directory.path()) + " --out " +
                                                      Quote(directory.path() / "eval"));
  CHECK(no_models.exit_code == 2);
  CHECK_THAT(no_models.err, Catch::Contains("models_info.json"));
}

}  // namespace
}  // namespace rrbench
