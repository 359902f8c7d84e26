// End to end: a tiny benchmark on disk, results in each accepted format, `rrbench eval`.
#include "metrics/evaluation.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>

#include "dataset/core/atomic_file.h"
#include "dataset/bop/benchmark_info.h"
#include "dataset/bop/bop_models.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"
#include "dataset/core/json_io.h"
#include "dataset/core/mesh_io.h"
#include "dataset/core/primitive_meshes.h"
#include "dataset/bop/results_io.h"
#include "support/run_command.h"

namespace rrbench::metrics {
namespace {

namespace fs = std::filesystem;
using testing::RunRrbench;

// One family, scene 1, images 0..4 of object 1 (a 6 x 8 x 10 cm box, d = sqrt(0.02) m) at 1 m;
// image 2 has visib_fract 0.05 (not evaluated); the object reappears at image 3.
// Results shift the box by d/20 along x (ADD = ADD-S = 0.05 d on every point) on images 0..3
// and give nothing on image 4 (tests/data/metrics/README.md, case D).
const double kDiameter = std::sqrt(0.02);

void WriteBenchmark(const fs::path& bench) {
  BenchmarkInfo info;
  FamilyInfo family;
  family.name = "franka";
  family.scene_ids = {1};
  family.obj_ids = {1};
  info.families = {family};
  info.objects[1] = ObjectInfo{"brick", "franka"};
  WriteBenchmarkInfo(info, bench);
  const Mesh box = MakeBox(Eigen::Vector3d(0.06, 0.08, 0.1));
  WritePly(box, ModelPath(bench / "models", 1));
  ModelInfo model = ComputeModelInfo(box);
  WriteModelsInfo({{1, model}}, bench / "models");
  BopScene scene;
  for (int im = 0; im <= 4; ++im) {
    CameraInfo camera;
    camera.intrinsics = Intrinsics::FromK((Eigen::Matrix3d() << 500, 0, 319.5, 0, 500, 239.5, 0, 0, 1).finished(), 640, 480);
    scene.cameras[im] = camera;
    GtPose pose;
    pose.obj_id = 1;
    pose.cam_from_obj.translation = Eigen::Vector3d(0, 0, 1);
    scene.gt[im] = {pose};
    GtInfo gt_info;
    gt_info.visib_fract = im == 2 ? 0.05 : 1.0;
    scene.gt_info[im] = {gt_info};
  }
  WriteBopSceneJson(scene, bench / "franka" / "000001");
  SceneEpisodes episodes;
  episodes.episodes = {{0, 1, 0, 0, 4}};
  LostReappearEvent event;
  event.obj_id = 1;
  event.episode_id = 0;
  event.last_visible_image = 1;
  event.reappear_image = 3;
  episodes.events = {event};
  WriteSceneEpisodes(episodes, bench / "franka" / "000001");
}

std::vector<FrameResult> Results() {
  std::vector<FrameResult> results;
  for (int im = 0; im <= 3; ++im) {
    FrameResult result;
    result.scene_id = 1;
    result.im_id = im;
    result.obj_id = 1;
    result.score = 1.0;
    result.time_s = 0.02;
    result.state = "tracking";
    result.cam_from_obj = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(kDiameter / 20.0, 0, 1));
    results.push_back(result);
  }
  return results;
}

void CheckCaseD(const nlohmann::json& scores) {
  // Evaluated: images 0, 1, 3, 4; errors 0.05 d on three, none on image 4.
  CHECK(scores["mean"]["frames"] == 4);
  CHECK(scores["mean"]["missing"] == 1);
  CHECK(scores["mean"]["add_auc"].get<double>() == Approx(37.5));
  CHECK(scores["mean"]["add_ar"].get<double>() == Approx(75.0));
  CHECK(scores["mean"]["adds_auc"].get<double>() == Approx(37.5));
  CHECK(scores["objects"]["1"]["adds_ar"].get<double>() == Approx(75.0));
  // The event: image 3 has every point within 0.1 d: success, delay 0; post window 3..4 with
  // image 4 missing: 0.5.
  CHECK(scores["events"]["all"]["success_rate"].get<double>() == Approx(100.0));
  CHECK(scores["events"]["all"]["median_delay"].get<double>() == Approx(0.0));
  CHECK(scores["events"]["all"]["post_adds"].get<double>() == Approx(50.0));
  CHECK(scores["events"]["all"]["post_add"].get<double>() == Approx(50.0));
  // State honesty: every result says "tracking" (or, in a BOP CSV or an ob_in_cam folder,
  // nothing, which counts as confident). Images 0, 1, 3 correct and confident; image 2 absent
  // with a pose (a ghost); image 4 visible without a pose (wrong and lost, detected at once).
  const nlohmann::json& honesty = scores["state_honesty"]["mean"];
  CHECK(honesty["frames"] == 5);
  CHECK(honesty["cells"]["correct_confident"] == 3);
  CHECK(honesty["cells"]["absent_confident"] == 1);
  CHECK(honesty["cells"]["wrong_lost"] == 1);
  CHECK(honesty["silent_failure_rate"].get<double>() == Approx(0.0));
  CHECK(honesty["ghost_rate"].get<double>() == Approx(100.0));
  CHECK(honesty["false_loss_rate"].get<double>() == Approx(0.0));
  CHECK(honesty["stretches"] == 2);
  CHECK(honesty["detected_stretches"] == 1);
  CHECK(honesty["median_detection_delay"].get<double>() == Approx(0.0));
  CHECK(scores["state_honesty"]["families"]["franka"]["ghost_rate"].get<double>() == Approx(100.0));
}

TEST_CASE("Evaluate: hand-computed scores from our JSONL, with the error cache", "[evaluation]") {
  testing::TemporaryDirectory dir;
  WriteBenchmark(dir.path() / "bench");
  WriteResultsJsonl(Results(), dir.path() / "rrtrack.jsonl");
  EvalOptions options;
  options.bench_dir = dir.path() / "bench";
  options.results_path = dir.path() / "rrtrack.jsonl";
  options.out_dir = dir.path() / "out";
  const EvalOutput first = Evaluate(options);
  CHECK_FALSE(first.cache_hit);
  CHECK(first.scores.method == "rrtrack");
  CheckCaseD(ReadJsonFile(first.scores_path));
  CHECK(first.scores_json["mean"]["fps"].get<double>() == Approx(50.0));  // 4 frames / 0.08 s
  CHECK(fs::exists(dir.path() / "out" / "scoring_context.json"));
  CHECK(fs::exists(dir.path() / "out" / "eval_config.json"));
  // Same inputs: the cached errors are reused. Other scoring options do not change the signature.
  options.scores.auc_method = AucMethod::kVocap;
  const EvalOutput second = Evaluate(options);
  CHECK(second.cache_hit);
  CHECK(second.frame_errors_path == first.frame_errors_path);
  // Other error options, or other results, do.
  options.errors.point_threshold_fraction = 0.2;
  const EvalOutput third = Evaluate(options);
  CHECK_FALSE(third.cache_hit);
  CHECK(third.frame_errors_path != first.frame_errors_path);
}

TEST_CASE("Evaluate: a BOP CSV and FoundationPose ob_in_cam folders give the same scores", "[evaluation]") {
  testing::TemporaryDirectory dir;
  WriteBenchmark(dir.path() / "bench");
  WriteBopResultsCsv(Results(), dir.path() / "bop" / "gigapose_mini-test.csv");
  const fs::path folder = dir.path() / "fp" / "000001_000001" / "ob_in_cam";
  for (const FrameResult& result : Results()) {
    const Eigen::Matrix4d m = result.cam_from_obj->ToMatrix();
    std::string text;
    for (int r = 0; r < 4; ++r) {
      char line[160];
      std::snprintf(line, sizeof(line), "%.18e %.18e %.18e %.18e\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
      text += line;
    }
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.txt", result.im_id);
    WriteFileAtomically(folder / name, text);
  }
  for (const fs::path& results : {dir.path() / "bop", dir.path() / "fp"}) {
    EvalOptions options;
    options.bench_dir = dir.path() / "bench";
    options.results_path = results;
    options.out_dir = dir.path() / ("out_" + results.filename().string());
    const EvalOutput output = Evaluate(options);
    CheckCaseD(output.scores_json);
  }
  CHECK(Evaluate(EvalOptions{dir.path() / "bench", dir.path() / "bop", dir.path() / "o", "", {}, {}, {}, true, {}, {}})
            .scores.method == "gigapose");
  // The same poses with a "lost" state where the object is absent: no ghost any more, and the
  // absence is a detected stretch.
  std::vector<FrameResult> honest = Results();
  honest[2].state = "lost";
  WriteResultsJsonl(honest, dir.path() / "honest.jsonl");
  const EvalOutput output =
      Evaluate(EvalOptions{dir.path() / "bench", dir.path() / "honest.jsonl", dir.path() / "oh", "", {}, {}, {}, true, {}, {}});
  CHECK(output.scores.mean_honesty.absent_lost == 1);
  CHECK(output.scores.mean_honesty.ghost_rate == Approx(0.0));
  CHECK(output.scores.mean_honesty.detected_stretches == 2);
}

// Case G (tests/data/metrics/README.md): ties decided as bop_toolkit decides them. A 36 x 48 x 80
// mm box (d = 100 mm exactly) in nine images; the estimates of images 3..6 are the truth moved by
// exactly 10 mm = 0.1 d. bop_toolkit measures in the files' millimetres, where every such error
// is exactly 10, and counts e < 0.1 d strictly: 3 of 9 correct (images 0..2 exact, 7 and 8 off by
// 50 mm). In metres the same errors round to either side of 0.1 d.
void WriteTieBenchmark(const fs::path& bench) {
  BenchmarkInfo info;
  FamilyInfo family;
  family.name = "franka";
  family.scene_ids = {1};
  family.obj_ids = {1};
  info.families = {family};
  info.objects[1] = ObjectInfo{"box", "franka"};
  WriteBenchmarkInfo(info, bench);
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i) {
    ply += std::to_string(i & 1 ? 18 : -18) + " " + std::to_string(i & 2 ? 24 : -24) + " " +
           std::to_string(i & 4 ? 40 : -40) + "\n";
  }
  ply += "3 0 2 1\n3 1 2 3\n3 4 5 6\n3 5 7 6\n3 0 1 4\n3 1 5 4\n3 2 6 3\n3 3 6 7\n3 0 4 2\n3 2 4 6\n3 1 3 5\n3 3 7 5\n";
  WriteFileAtomically(ModelPath(bench / "models", 1), ply);
  WriteFileAtomically(bench / "models" / "models_info.json",
                      R"({"1": {"diameter": 100.0, "min_x": -18.0, "min_y": -24.0, "min_z": -40.0, )"
                      R"("size_x": 36.0, "size_y": 48.0, "size_z": 80.0}})");
  BopScene scene;
  for (int im = 0; im < 9; ++im) {
    CameraInfo camera;
    camera.intrinsics = Intrinsics::FromK((Eigen::Matrix3d() << 500, 0, 319.5, 0, 500, 239.5, 0, 0, 1).finished(), 640, 480);
    scene.cameras[im] = camera;
    GtPose pose;
    pose.obj_id = 1;
    scene.gt[im] = {pose};
    GtInfo gt_info;
    gt_info.visib_fract = 1.0;
    scene.gt_info[im] = {gt_info};
  }
  WriteBopSceneJson(scene, bench / "franka" / "000001");
  SceneEpisodes episodes;
  episodes.episodes = {{0, 1, 0, 0, 8}};
  WriteSceneEpisodes(episodes, bench / "franka" / "000001");
}

TEST_CASE("Evaluate: an error of exactly 0.1 d in the files' millimetres is not correct, as in bop_toolkit",
          "[evaluation][bop]") {
  testing::TemporaryDirectory dir;
  WriteTieBenchmark(dir.path() / "bench");
  // Ground truth (mm) and the estimate's offset from it (mm), image by image.
  const int truth[9][3] = {{0, 0, 500}, {-37, 21, 640}, {120, -80, 910}, {17, -3, 777},    {-61, 44, 1203},
                           {93, 12, 655}, {-5, -71, 931}, {29, 30, 820}, {-40, 8, 702}};
  const int offset[9][3] = {{0, 0, 0},   {0, 0, 0},  {0, 0, 0}, {10, 0, 0}, {0, -10, 0},
                            {0, 0, 10}, {-10, 0, 0}, {50, 0, 0}, {0, 0, -50}};
  const std::string identity = "[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]";
  std::string gt = "{";
  std::string csv = "scene_id,im_id,obj_id,score,R,t,time\n";
  for (int im = 0; im < 9; ++im) {
    gt += std::string(im ? ", " : "") + "\"" + std::to_string(im) + "\": [{\"cam_R_m2c\": " + identity +
          ", \"cam_t_m2c\": [" + std::to_string(truth[im][0]) + ", " + std::to_string(truth[im][1]) + ", " +
          std::to_string(truth[im][2]) + "], \"obj_id\": 1}]";
    csv += "1," + std::to_string(im) + ",1,1.0,1 0 0 0 1 0 0 0 1," + std::to_string(truth[im][0] + offset[im][0]) + " " +
           std::to_string(truth[im][1] + offset[im][1]) + " " + std::to_string(truth[im][2] + offset[im][2]) + ",0.01\n";
  }
  WriteFileAtomically(dir.path() / "bench" / "franka" / "000001" / "scene_gt.json", gt + "}");
  WriteFileAtomically(dir.path() / "results" / "tie_lmo-test.csv", csv);
  EvalOptions options;
  options.bench_dir = dir.path() / "bench";
  options.results_path = dir.path() / "results";
  options.out_dir = dir.path() / "out";
  const EvalOutput output = Evaluate(options);
  CHECK(output.scores.mean.frames == 9);
  CHECK(output.scores.mean.add_ar == Approx(100.0 * 3.0 / 9.0));
  CHECK(output.scores.mean.adds_ar == Approx(100.0 * 3.0 / 9.0));
  // The same poses through our JSONL (written from metres, read back as millimetres): the same.
  const std::vector<FrameResult> results = ReadBopResultsCsv(dir.path() / "results" / "tie_lmo-test.csv");
  WriteResultsJsonl(results, dir.path() / "tie.jsonl");
  options.results_path = dir.path() / "tie.jsonl";
  options.out_dir = dir.path() / "out_jsonl";
  CHECK(Evaluate(options).scores.mean.add_ar == Approx(100.0 * 3.0 / 9.0));
  // A tie at the absolute 0.1 m = 100 mm is not below it either (AUC term exactly 0 there).
  const std::vector<FrameErrorRecord> records = ReadFrameErrorsCsv(output.frame_errors_path);
  REQUIRE(records.size() == 9);
  for (int im = 3; im <= 6; ++im) CHECK(records[im].error.add == 10.0);
  CHECK(records[7].error.add == 50.0);
}

TEST_CASE("A BOP target list restricts the evaluated images", "[evaluation][bop]") {
  testing::TemporaryDirectory dir;
  WriteTieBenchmark(dir.path() / "bench");
  // Every estimate 0, 10 (the tie: not below 0.1 d) or 50 mm off, as in the tie case: exact on
  // images 0..2, 10 mm on 3..6, 50 mm on 7 and 8.
  std::string csv = "scene_id,im_id,obj_id,score,R,t,time\n";
  const int offset_mm[9] = {0, 0, 0, 10, 10, 10, 10, 50, 50};
  for (int im = 0; im < 9; ++im) {
    csv += "1," + std::to_string(im) + ",1,1.0,1 0 0 0 1 0 0 0 1," + std::to_string(offset_mm[im]) + " 0 0,0.01\n";
  }
  WriteFileAtomically(dir.path() / "results" / "r.csv", csv);
  // Images 0, 1, 3 and 7 of object 1 (and an image of another object, which changes nothing).
  WriteFileAtomically(dir.path() / "targets.json",
                      R"([{"scene_id": 1, "im_id": 0, "obj_id": 1, "inst_count": 1},)"
                      R"( {"scene_id": 1, "im_id": 1, "obj_id": 1, "inst_count": 1},)"
                      R"( {"scene_id": 1, "im_id": 3, "obj_id": 1, "inst_count": 1},)"
                      R"( {"scene_id": 1, "im_id": 7, "obj_id": 1, "inst_count": 1},)"
                      R"( {"scene_id": 1, "im_id": 8, "obj_id": 2, "inst_count": 1}])");
  EvalOptions options;
  options.bench_dir = dir.path() / "bench";
  options.results_path = dir.path() / "results";
  options.out_dir = dir.path() / "out";
  const EvalOutput all = Evaluate(options);
  CHECK(all.scores.mean.frames == 9);
  CHECK(all.scores.mean.add_ar == Approx(100.0 * 3.0 / 9.0));
  options.targets_file = dir.path() / "targets.json";
  const EvalOutput listed = Evaluate(options);
  CHECK_FALSE(listed.cache_hit);  // the list enters the signature
  CHECK(listed.scores.mean.frames == 4);
  CHECK(listed.scores.mean.add_ar == Approx(50.0));  // images 0 and 1 below 0.1 d, 3 and 7 not
  CHECK(listed.scores_json["diagnostics"]["episode_images_outside_targets"] == 5);
  // A malformed list is one line naming the file and key.
  WriteFileAtomically(dir.path() / "bad.json", R"([{"scene_id": 1, "im_id": 0, "obj_id": 1}])");
  options.targets_file = dir.path() / "bad.json";
  CHECK_THROWS_WITH(Evaluate(options), Catch::Contains("bad.json") && Catch::Contains("inst_count"));
}

TEST_CASE("rrbench eval writes scores.json and reports bad results in one line with exit 2", "[evaluation]") {
  testing::TemporaryDirectory dir;
  WriteBenchmark(dir.path() / "bench");
  WriteResultsJsonl(Results(), dir.path() / "rrtrack.jsonl");
  const std::string common = "eval --bench '" + (dir.path() / "bench").string() + "' --out '" +
                             (dir.path() / "out").string() + "' --results ";
  const auto output = RunRrbench(common + "'" + (dir.path() / "rrtrack.jsonl").string() + "' --method RRTrack");
  INFO(output.err);
  REQUIRE(output.exit_code == 0);
  CHECK(output.out.find("RRTrack") != std::string::npos);
  CheckCaseD(ReadJsonFile(dir.path() / "out" / "scores.json"));

  std::vector<FrameResult> bad = Results();
  bad[1].obj_id = 42;
  WriteResultsJsonl(bad, dir.path() / "unknown.jsonl");
  const auto unknown = RunRrbench(common + "'" + (dir.path() / "unknown.jsonl").string() + "'");
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.err.find("obj_id") != std::string::npos);
  CHECK(std::count(unknown.err.begin(), unknown.err.end(), '\n') == 1);

  bad = Results();
  bad.push_back(bad[0]);
  WriteResultsJsonl(bad, dir.path() / "duplicated.jsonl");
  const auto duplicated = RunRrbench(common + "'" + (dir.path() / "duplicated.jsonl").string() + "'");
  CHECK(duplicated.exit_code == 2);
  CHECK(duplicated.err.find("duplicated frame") != std::string::npos);
  CHECK(RunRrbench("eval --help").out.find("Examples") != std::string::npos);
}

}  // namespace
}  // namespace rrbench::metrics
