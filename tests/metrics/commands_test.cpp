// The metrics subcommands of the rrbench binary: report, compare, bench metrics.
#include <catch2/catch.hpp>
#include <filesystem>

#include "dataset/core/atomic_file.h"
#include "dataset/core/json_io.h"
#include "metrics/metrics_benchmark.h"
#include "metrics/recovery_funnel.h"
#include "metrics/scores_json.h"
#include "support/run_command.h"

namespace rrbench::metrics {
namespace {

namespace fs = std::filesystem;
using testing::RunRrbench;

const std::string kData = RRBENCH_TEST_DATA_DIR "/metrics/";

// An evaluation folder as `rrbench eval` writes it, from the hand-computed records.
fs::path WriteEvaluation(const fs::path& dir, const std::string& method, const std::string& csv) {
  fs::create_directories(dir);
  fs::copy_file(kData + csv, dir / "frame_errors.0123456789abcdef.csv", fs::copy_options::overwrite_existing);
  fs::copy_file(kData + "scoring_context.json", dir / "scoring_context.json", fs::copy_options::overwrite_existing);
  const GroundTruth context = ReadScoringContext(dir / "scoring_context.json");
  const MethodScores scores = ComputeScores(method, ReadFrameErrorsCsv(dir / "frame_errors.0123456789abcdef.csv"),
                                            context.families, context.objects, context.events, ScoreOptions{});
  RuntimeGroup group;
  group.frames = 3;
  group.mean_total_ms = 18.0;
  group.mean_module_ms = {{"vos", 7.5}};
  nlohmann::ordered_json json = ScoresToJson(scores, {{"all", group}});
  json["frame_errors"] = "frame_errors.0123456789abcdef.csv";
  json["scoring_context"] = "scoring_context.json";
  WriteJsonFile(nlohmann::json(json), dir / "scores.json");
  return dir / "scores.json";
}

TEST_CASE("rrbench report rebuilds tables and plots from scores.json", "[commands]") {
  testing::TemporaryDirectory dir;
  const fs::path a = WriteEvaluation(dir.path() / "a", "A", "aggregation_case.csv");
  const fs::path b = WriteEvaluation(dir.path() / "b", "B", "timeline_case.csv");
  const auto output = RunRrbench("report '" + a.string() + "' '" + b.string() + "' --out '" +
                                 (dir.path() / "report").string() + "'");
  INFO(output.err);
  REQUIRE(output.exit_code == 0);
  CHECK(output.out.find("| MEAN |  | 27.5 |") != std::string::npos);
  for (const char* file : {"accuracy.md", "accuracy.tex", "accuracy.csv", "accuracy.json", "summary.md",
                           "recovery.tex", "runtime_A.md", "plots/fps_vs_adds_ar.png"}) {
    CHECK(fs::exists(dir.path() / "report" / file));
  }
  // Rescoring with another AUC changes the AUC, not the AR, without recomputing errors.
  const auto vocap = RunRrbench("report '" + a.string() + "' --no-plots --auc vocap --json --out '" +
                                (dir.path() / "vocap").string() + "'");
  REQUIRE(vocap.exit_code == 0);
  const nlohmann::json json = nlohmann::json::parse(vocap.out);
  CHECK(json["methods"][0]["add_ar"].get<double>() == Approx(55.0));
  CHECK(json["methods"][0]["add_auc"].get<double>() > 27.5);
  CHECK_FALSE(fs::exists(dir.path() / "vocap" / "plots"));
}

TEST_CASE("rrbench report writes the recovery funnel of each method that logged recovery work", "[commands]") {
  testing::TemporaryDirectory dir;
  const fs::path a = WriteEvaluation(dir.path() / "a", "A", "aggregation_case.csv");
  const fs::path b = WriteEvaluation(dir.path() / "b", "B", "timeline_case.csv");
  const GroundTruth context = ReadScoringContext(dir.path() / "a" / "scoring_context.json");
  RecoveryFunnel funnel;
  funnel.all = {7, 6, 4, 3, 2, 1};
  funnel.families[context.families.front()] = funnel.all;
  nlohmann::json scores = ReadJsonFile(a);
  scores["recovery_funnel"] = FunnelToJson(funnel, context.families);
  WriteJsonFile(scores, a);
  const fs::path out = dir.path() / "report";
  const auto output = RunRrbench("report '" + a.string() + "' '" + b.string() + "' --no-plots --out '" +
                                 out.string() + "'");
  INFO(output.err);
  REQUIRE(output.exit_code == 0);
  CHECK(output.out.find("| all | 7 | 6 | 4 | 3 | 2 | 1 |") != std::string::npos);
  REQUIRE(fs::exists(out / "funnel_A.md"));
  CHECK_FALSE(fs::exists(out / "funnel_B.md"));  // B logged no recovery work
  // A malformed funnel is one line naming the file and the field.
  scores["recovery_funnel"]["all"].erase("region");
  WriteJsonFile(scores, a);
  const auto bad = RunRrbench("report '" + a.string() + "' --no-plots --out '" + (dir.path() / "bad").string() + "'");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("region") != std::string::npos);
}

TEST_CASE("rrbench report rejects a missing scores.json and an unknown format", "[commands]") {
  testing::TemporaryDirectory dir;
  CHECK(RunRrbench("report '" + (dir.path() / "none.json").string() + "' --out '" + dir.path().string() + "'")
            .exit_code == 2);
  const fs::path a = WriteEvaluation(dir.path() / "a", "A", "aggregation_case.csv");
  const auto output = RunRrbench("report '" + a.string() + "' --format docx --out '" + dir.path().string() + "'");
  CHECK(output.exit_code == 2);
  CHECK(output.err.find("--format") != std::string::npos);
}

TEST_CASE("rrbench report refuses scores of different benchmarks", "[commands]") {
  testing::TemporaryDirectory dir;
  const fs::path a = WriteEvaluation(dir.path() / "a", "A", "aggregation_case.csv");
  const fs::path b = WriteEvaluation(dir.path() / "b", "B", "aggregation_case.csv");
  nlohmann::json context = ReadJsonFile(dir.path() / "b" / "scoring_context.json");
  context["events"].erase(0);
  WriteJsonFile(context, dir.path() / "b" / "scoring_context.json");
  const auto output = RunRrbench("report '" + a.string() + "' '" + b.string() + "' --out '" +
                                 (dir.path() / "report").string() + "'");
  CHECK(output.exit_code == 2);
  CHECK(output.err.find("same benchmark") != std::string::npos);
}

TEST_CASE("rrbench compare exits 0 within tolerance, 1 beyond it, 2 on bad input", "[commands]") {
  testing::TemporaryDirectory dir;
  const fs::path a = WriteEvaluation(dir.path() / "a", "A", "aggregation_case.csv");
  const auto same = RunRrbench("compare '" + a.string() + "' '" + a.string() + "'");
  CHECK(same.exit_code == 0);
  CHECK(same.out.find("0 beyond tolerance") != std::string::npos);
  nlohmann::json changed = ReadJsonFile(a);
  changed["mean"]["adds_ar"] = changed["mean"]["adds_ar"].get<double>() - 1.0;
  WriteJsonFile(changed, dir.path() / "changed.json");
  const auto worse = RunRrbench("compare '" + a.string() + "' '" + (dir.path() / "changed.json").string() +
                                "' --tolerance 0.5 --out '" + (dir.path() / "diff.md").string() + "'");
  CHECK(worse.exit_code == 1);
  CHECK(worse.out.find("mean.adds_ar") != std::string::npos);
  CHECK(fs::exists(dir.path() / "diff.md"));
  CHECK(RunRrbench("compare '" + a.string() + "' '" + (dir.path() / "changed.json").string() + "' --tolerance 2")
            .exit_code == 0);
  CHECK(RunRrbench("compare '" + a.string() + "' '" + (dir.path() / "missing.json").string() + "'").exit_code == 2);
}

TEST_CASE("rrbench bench metrics runs a small workload and prints JSON", "[commands]") {
  const auto output = RunRrbench("bench metrics --frames 300 --points 200 --threads 1 --json");
  INFO(output.err);
  REQUIRE(output.exit_code == 0);
  const nlohmann::json json = nlohmann::json::parse(output.out);
  CHECK(json["frames"] == 300);
  CHECK(json["points"] == 200);
  CHECK(json["threads"] == 1);
  CHECK(json["total_s"].get<double>() > 0.0);
  CHECK(RunRrbench("bench metrics --frames 0").exit_code == 2);
  CHECK(RunRrbench("bench metrics --help").out.find("Examples") != std::string::npos);
}

TEST_CASE("The metrics benchmark workload is deterministic", "[commands]") {
  MetricsBenchmarkOptions options;
  options.frames = 1200;
  options.points = 150;
  const MetricsBenchmarkResult first = RunMetricsBenchmark(options);
  const MetricsBenchmarkResult second = RunMetricsBenchmark(options);
  CHECK(first.scores.mean.frames == second.scores.mean.frames);
  CHECK(first.scores.mean.adds_auc == second.scores.mean.adds_auc);
  CHECK(first.scores.events.events == second.scores.events.events);
  CHECK(first.scores.events.events > 0);
  // Most estimates are near the truth, 5 % are missing.
  CHECK(first.scores.mean.adds_ar > 50.0);
  CHECK(first.scores.mean.missing > 0);
}

}  // namespace
}  // namespace rrbench::metrics
