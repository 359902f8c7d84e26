#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/render/embree_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/atomic_file.h"
#include "dataset/core/json_io.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/render/renderer.h"
#include "dataset/bop/results_io.h"
#include "dataset/render/sensor_model.h"
#include "support/run_command.h"
#include "support/tiny_benchmark.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

TEST_CASE("rrbench track runs poseonly over every episode and writes its results", "[track_command]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench);
  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"type", "poseonly"}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 96}}}}, config);
  const fs::path out = directory.path() / "out";
  const testing::CommandOutput run = RunRrbench("track --bench " + Quote(bench) + " --tracker poseonly --config " +
                                                Quote(config) + " --out " + Quote(out) + " --jobs 2");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const std::vector<FrameResult> results = ReadResultsJsonl(out / "results.jsonl");
  REQUIRE(results.size() == 6);
  CHECK(results[0].state == "initialised");
  const BopScene truth = ReadBopScene(bench / "tiny" / "000001");
  for (const FrameResult& result : results) {
    REQUIRE(result.cam_from_obj.has_value());
    CHECK(result.scene_id == 1);
    CHECK(result.obj_id == 1);
    const Rigid3d& gt = truth.gt.at(result.im_id).at(0).cam_from_obj;
    CHECK((result.cam_from_obj->translation - gt.translation).norm() < 0.003);
    if (result.im_id > 0) {
      CHECK(result.state == "tracking");
      CHECK(result.module_ms.count("refine") == 1);
      CHECK(result.time_s > 0.0);
    }
  }
  CHECK(ReadBopResultsCsv(out / "results_bop.csv").size() == 6);
  const nlohmann::json resolved = ReadJsonFile(out / "config.json");
  CHECK(resolved.at("tracker").at("type") == "poseonly");
  CHECK(resolved.at("tracker").at("viewpoint_model").at("n_divides") == 2);
  CHECK(resolved.at("tracker").at("refiner").contains("depth_sigmas"));
  // The viewpoint model was cached, and a second run reuses it.
  bool cached = false;
  for (const auto& entry : fs::directory_iterator(out / "viewpoint_models")) cached = cached || entry.path().extension() == ".vpm";
  CHECK(cached);
}

TEST_CASE("rrbench track rejects an unknown tracker and a mismatched config", "[track_command]") {
  testing::TemporaryDirectory directory;
  const testing::CommandOutput unknown = RunRrbench("track --bench " + Quote(directory.path()) +
                                                    " --tracker magic --out " + Quote(directory.path() / "out"));
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.err, Catch::Contains("poseonly"));
  const fs::path config = directory.path() / "c.json";
  WriteJsonFile({{"type", "poseonly"}, {"refiner", {{"unknown_key", 1}}}}, config);
  const testing::CommandOutput bad = RunRrbench("track --bench " + Quote(directory.path()) + " --tracker poseonly --config " +
                                                Quote(config) + " --out " + Quote(directory.path() / "out"));
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("unknown_key"));
  CHECK_FALSE(fs::exists(directory.path() / "out"));  // nothing left behind
}

TEST_CASE("rrbench bench refine prints JSON with the per-stage breakdown", "[bench_command]") {
  const testing::CommandOutput run = RunRrbench("bench refine --json --frames 5 --slices 12 --sensor perfect");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  CHECK(report.at("setup").at("frames") == 5);
  for (const char* part : {"refine", "mask_render", "rank"}) CHECK(report.at("median_ms").at(part).get<double>() > 0.0);
  for (const char* stage : {"correspondence_region", "correspondence_depth", "solve"}) {
    CHECK(report.at("refine_stages_median_ms").contains(stage));
  }
  CHECK(report.at("refine_median_error").at("translation_mm").get<double>() < 5.0);
}

}  // namespace
}  // namespace rrbench

namespace rrbench {
namespace {

TEST_CASE("rrbench run generates, tracks with every tracker, evaluates and reports", "[run_command]") {
  testing::TemporaryDirectory directory;
  const fs::path config = directory.path() / "trackers.json";
  WriteJsonFile({{"poseonly", {{"viewpoint_model", {{"n_divides", 1}, {"image_size", 64}}}}}}, config);
  const fs::path out = directory.path() / "run";
  const std::string preset = (fs::path(RRBENCH_TEST_DATA_DIR) / "scenes" / "tiny.json").string();
  const testing::CommandOutput run =
      RunRrbench("run --preset " + Quote(preset) + " --out " + Quote(out) + " --config " + Quote(config));
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Catch::Contains("poseonly ADD-S AR"));
  CHECK(fs::exists(out / "bench" / "benchmark.json"));
  for (const char* tracker : {"poseonly", "gigapose", "rgbtrack", "rrtrack"}) {
    INFO(tracker);
    CHECK(fs::exists(out / "track" / tracker / "results.jsonl"));
    CHECK(fs::exists(out / "eval" / tracker / "scores.json"));
    CHECK_THAT(run.out, Catch::Contains(std::string(tracker) + " ADD-S AR"));
  }
  const std::string report = ReadFileToString(out / "report.md");
  CHECK_THAT(report, Catch::Contains("Table II") && Catch::Contains("MEAN"));
  const testing::CommandOutput bad = RunRrbench("run --preset " + Quote(preset) + " --out " + Quote(out) +
                                                " --config " + Quote(directory.path() / "missing.json"));
  CHECK(bad.exit_code == 2);
}

}  // namespace
}  // namespace rrbench

namespace rrbench {
namespace {

TEST_CASE("rrbench bench track reports frame and module times per state and leaves nothing behind",
          "[track_command]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench);
  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"type", "rrtrack"}, {"viewpoint_model", {{"n_divides", 1}, {"image_size", 64}}},
                 {"template_bank", {{"offline_n_divides", 0}, {"offline_inplane_steps", 4}}}},
                config);
  const std::vector<fs::path> before(fs::directory_iterator(fs::temp_directory_path()), fs::directory_iterator());
  const testing::CommandOutput run = RunRrbench("bench track --bench " + Quote(bench) + " --tracker rrtrack --config " +
                                                Quote(config) + " --json");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  CHECK(report.at("episodes") == 1);
  CHECK(report.at("all").at("frames") == 5);  // the initialising frame is not timed
  CHECK(report.at("all").at("median_ms").get<double>() > 0.0);
  CHECK(report.at("fps").get<double>() > 0.0);
  CHECK(report.at("all").at("modules").contains("refine"));
  CHECK(report.at("all").at("modules").contains("segment"));
  int state_frames = 0;
  for (const auto& item : report.at("states").items()) state_frames += item.value().at("frames").get<int>();
  CHECK(state_frames == 5);
  const std::vector<fs::path> after(fs::directory_iterator(fs::temp_directory_path()), fs::directory_iterator());
  int scratch_left = 0;
  for (const fs::path& path : after) {
    const bool is_new = std::find(before.begin(), before.end(), path) == before.end();
    scratch_left += is_new && path.filename().string().rfind("rrbench-bench-track-", 0) == 0;
  }
  CHECK(scratch_left == 0);
}

TEST_CASE("rrbench bench segmenter and templates time RRTrack's parts on a benchmark's frames", "[bench_command]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench);
  const testing::CommandOutput segmenter = RunRrbench("bench segmenter --bench " + Quote(bench) + " --json");
  INFO(segmenter.err);
  REQUIRE(segmenter.exit_code == 0);
  const nlohmann::json segments = nlohmann::json::parse(segmenter.out);
  CHECK(segments.at("setup").at("frames") == 5);  // the first image initialises the memory
  CHECK(segments.at("measures").at("propagate_ms").at("count") == 5);
  CHECK(segments.at("measures").at("propagate_ms").at("median").get<double>() > 0.0);
  CHECK(segments.at("measures").at("propagate_iou").at("median").get<double>() > 0.5);
  CHECK(segments.at("measures").at("search_ms").at("count") == 1);

  const testing::CommandOutput templates = RunRrbench("bench templates --bench " + Quote(bench) +
                                                      " --offline-n-divides 0 --offline-inplane-steps 4 --json");
  INFO(templates.err);
  REQUIRE(templates.exit_code == 0);
  const nlohmann::json bank = nlohmann::json::parse(templates.out);
  CHECK(bank.at("setup").at("objects") == 1);
  CHECK(bank.at("setup").at("templates_per_object") == 12 * 4);
  CHECK(bank.at("setup").at("frames") == 6);
  CHECK(bank.at("measures").at("descriptor_ms").at("median").get<double>() > 0.0);
  CHECK(bank.at("measures").at("build_offline_ms").at("count") == 1);

  CHECK(RunRrbench("bench templates --bench " + Quote(bench) + " --offline-inplane-steps 0").exit_code == 2);
  CHECK(RunRrbench("bench segmenter").exit_code != 0);  // --bench is required
}

}  // namespace
}  // namespace rrbench

namespace rrbench {
namespace {

// Everything a tracker decided in one frame (not its timings).
std::string Decisions(const FrameResult& result) {
  nlohmann::json entry = {{"im_id", result.im_id}, {"state", result.state}, {"score", result.score},
                          {"signals", result.signals}};
  if (result.cam_from_obj) {
    const Eigen::Matrix4d m = result.cam_from_obj->ToMatrix();
    entry["pose"] = std::vector<double>(m.data(), m.data() + 16);
  }
  return entry.dump();
}

TEST_CASE("rrbench track gives the same rrtrack results whether it builds the viewpoint models or loads them",
          "[track_command]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench);
  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"type", "rrtrack"}, {"viewpoint_model", {{"n_divides", 1}, {"image_size", 64}}},
                 {"template_bank", {{"offline_n_divides", 0}, {"offline_inplane_steps", 4}}}},
                config);
  const auto track = [&](const std::string& name, const std::string& extra) {
    const testing::CommandOutput run = RunRrbench("track --bench " + Quote(bench) + " --tracker rrtrack --config " +
                                                  Quote(config) + " --out " + Quote(directory.path() / name) + extra);
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    return ReadResultsJsonl(directory.path() / name / "results.jsonl");
  };
  // The first run builds the models in-process and writes the cache; the second loads it.
  const std::vector<FrameResult> built = track("built", "");
  const fs::path cache = directory.path() / "built" / "viewpoint_models";
  REQUIRE(fs::exists(cache));
  const std::vector<FrameResult> loaded = track("loaded", " --cache " + Quote(cache));
  REQUIRE(built.size() == 6);
  REQUIRE(loaded.size() == built.size());
  int differing = 0;
  for (size_t i = 0; i < built.size(); ++i) differing += Decisions(built[i]) != Decisions(loaded[i]);
  CHECK(differing == 0);
}

}  // namespace
}  // namespace rrbench
