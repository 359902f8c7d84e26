#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dataset/bop/bop_scene.h"
#include "dataset/core/json_io.h"
#include "support/run_command.h"
#include "support/temporary_directory.h"
#include "support/tiny_benchmark.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

nlohmann::json LoggedPose(const Rigid3d& cam_from_obj) {
  const Eigen::AngleAxisd rotation(cam_from_obj.rotation);
  const Eigen::Vector3d vector = rotation.angle() * rotation.axis();
  const Eigen::Vector3d& t = cam_from_obj.translation;
  return {vector.x(), vector.y(), vector.z(), t.x(), t.y(), t.z()};
}

nlohmann::json Hypothesis(const Rigid3d& refined, double cue) {
  return {{"region", 0},
          {"source", "online"},
          {"similarity", nullptr},
          {"initial", LoggedPose(refined)},
          {"refined", LoggedPose(refined)},
          {"diverged", false},
          {"P", cue},
          {"S", cue},
          {"score", 0.0},
          {"features",
           {{"depth_inliers", cue}, {"free_space", 1.0 - cue}, {"silhouette", cue}, {"color", 0.5},
            {"compared_pixels", 100}}},
          {"accepted", false}};
}

/// Results of the tiny benchmark whose every frame logs two recovery hypotheses: one at the
/// truth with strong cues (`good_cue`) and one 10 cm off with weak ones (`1 - good_cue`).
void WriteResults(const fs::path& bench, const fs::path& path, double good_cue) {
  const BopScene truth = ReadBopScene(bench / "tiny" / "000001");
  std::ofstream out(path);
  for (const auto& [im_id, poses] : truth.gt) {
    const Rigid3d& gt = poses.at(0).cam_from_obj;
    Rigid3d off = gt;
    off.translation += Eigen::Vector3d(0.1, 0.0, 0.0);
    // A little spread so the fit sees more than two points.
    const double jitter = 0.01 * (im_id % 3);
    nlohmann::json hypotheses = {Hypothesis(gt, good_cue - jitter), Hypothesis(off, 1.0 - good_cue + jitter)};
    const nlohmann::json row = {
        {"scene_id", 1},
        {"im_id", im_id},
        {"obj_id", 1},
        {"episode_id", 0},
        {"score", 0.5},
        {"cam_R_m2c", nullptr},
        {"cam_t_m2c", nullptr},
        {"time_s", 0.001},
        {"state", "lost"},
        {"signals",
         {{"recovery", {{"regions", nlohmann::json::array()}, {"hypotheses", hypotheses}, {"hypotheses_tried", 2}}}}}};
    out << row.dump() << '\n';
  }
}

TEST_CASE("rrbench fit ranker fits weights that rank correct hypotheses first, and --evaluate scores a file",
          "[fit_command]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench, 8);
  const fs::path results = directory.path() / "results.jsonl";
  WriteResults(bench, results, 0.8);
  const fs::path fitted = directory.path() / "ranker.json";
  const std::string fit =
      "fit ranker --bench " + Quote(bench) + " --results " + Quote(results) + " --out " + Quote(fitted);
  const testing::CommandOutput run = RunRrbench(fit);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  CHECK(report.at("samples") == 16);
  CHECK(report.at("correct") == 8);
  CHECK(report.at("roc_auc_all").at("fitted").get<double>() == Approx(1.0));
  // The strong cues of the correct hypotheses must get positive weights.
  CHECK(report.at("fitted").at("weight_silhouette").get<double>() > 0.0);
  // Per family: the tiny benchmark's one family holds every sample. Its correct hypotheses have
  // the higher silhouette and the fewer free-space violations, and the colour does not separate.
  const nlohmann::json& tiny = report.at("roc_auc_by_family").at("tiny");
  CHECK(tiny.at("samples") == 16);
  CHECK(tiny.at("correct") == 8);
  CHECK(tiny.at("fitted").get<double>() == Approx(1.0));
  CHECK(tiny.at("cues").at("silhouette").get<double>() == Approx(1.0));
  CHECK(tiny.at("cues").at("free_space").get<double>() == Approx(1.0));
  CHECK(tiny.at("cues").at("color").get<double>() == Approx(0.5));
  REQUIRE(fs::exists(fitted));
  // Same input, same weights.
  const std::string first = ReadJsonFile(fitted).dump();
  REQUIRE(RunRrbench(fit).exit_code == 0);
  CHECK(ReadJsonFile(fitted).dump() == first);

  // Judged on results where the cues point the other way, the same weights rank every pair wrong.
  const fs::path inverted = directory.path() / "inverted.jsonl";
  WriteResults(bench, inverted, 0.2);
  const testing::CommandOutput evaluation = RunRrbench("fit ranker --bench " + Quote(bench) + " --results " +
                                                       Quote(inverted) + " --evaluate " + Quote(fitted));
  INFO(evaluation.err);
  REQUIRE(evaluation.exit_code == 0);
  const nlohmann::json judged = nlohmann::json::parse(evaluation.out);
  CHECK(judged.at("samples") == 16);
  CHECK(judged.at("roc_auc_all").at("evaluated").get<double>() == Approx(0.0));
  CHECK(judged.at("roc_auc_by_family").at("tiny").at("evaluated").get<double>() == Approx(0.0));
  CHECK(judged.at("evaluated_weights") == report.at("fitted"));
  CHECK(judged.contains("fitted") == false);
  // Weights that point the other way rank every pair of the fitting data wrong, while the base
  // (default) weights, scored beside them, do not.
  nlohmann::json negated = ReadJsonFile(fitted);
  for (const char* key : {"bias", "weight_inliers", "weight_free_space", "weight_silhouette", "weight_color"}) {
    negated[key] = -negated.at(key).get<double>();
  }
  const fs::path negated_path = directory.path() / "negated.json";
  WriteJsonFile(negated, negated_path);
  const testing::CommandOutput against = RunRrbench("fit ranker --bench " + Quote(bench) + " --results " +
                                                    Quote(results) + " --evaluate " + Quote(negated_path));
  REQUIRE(against.exit_code == 0);
  const nlohmann::json against_report = nlohmann::json::parse(against.out);
  CHECK(against_report.at("roc_auc_all").at("evaluated").get<double>() == Approx(0.0));
  CHECK(against_report.at("roc_auc_all").at("base").get<double>() > 0.5);
  // --evaluate writes nothing.
  CHECK(ReadJsonFile(fitted).dump() == first);
}

TEST_CASE("rrbench fit ranker rejects bad input with one line and exit code 2", "[fit_command]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench, 4);
  const fs::path results = directory.path() / "results.jsonl";
  WriteResults(bench, results, 0.8);
  const std::string base = "fit ranker --bench " + Quote(bench) + " --results " + Quote(results);
  // Neither --out nor --evaluate.
  const testing::CommandOutput neither = RunRrbench(base);
  CHECK(neither.exit_code == 2);
  CHECK_THAT(neither.err, Catch::Contains("--out"));
  // Both.
  CHECK(RunRrbench(base + " --out " + Quote(directory.path() / "a.json") + " --evaluate " +
                   Quote(directory.path() / "a.json"))
            .exit_code == 2);
  // One class only: every hypothesis correct.
  std::ofstream(results, std::ios::trunc);
  const testing::CommandOutput empty = RunRrbench(base + " --out " + Quote(directory.path() / "b.json"));
  CHECK(empty.exit_code == 2);
  CHECK_FALSE(fs::exists(directory.path() / "b.json"));
}

}  // namespace
}  // namespace rrbench
