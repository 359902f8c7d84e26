#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dataset/core/json_io.h"
#include "support/run_command.h"
#include "support/temporary_directory.h"
#include "support/tiny_benchmark.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

const nlohmann::json* FindCell(const nlohmann::json& report, const std::string& family, const std::string& bin,
                               const std::string& start) {
  for (const nlohmann::json& cell : report.at("cells")) {
    if (cell.at("family") == family && cell.at("visib_bin") == bin && cell.at("start") == start) return &cell;
  }
  return nullptr;
}

TEST_CASE("rrbench diagnose refiner measures the basin per family and start, deterministically",
          "[diagnose_command]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench, 14);
  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"viewpoint_model", {{"n_divides", 2}, {"image_size", 96}}}}, config);
  const std::string command =
      "diagnose refiner --bench " + Quote(bench) + " --stride 2 --config " + Quote(config) + " --json";
  const testing::CommandOutput run = RunRrbench(command);
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  REQUIRE(report.at("samples").get<int>() > 0);

  const nlohmann::json* truth = FindCell(report, "all", "all", "truth");
  REQUIRE(truth != nullptr);
  CHECK(truth->at("frames") == report.at("samples"));
  // Starting at the truth, the start is exact and the refiner must stay on the object.
  CHECK(truth->at("start_correct") == truth->at("frames"));
  CHECK(truth->at("median_start_adds_d").get<double>() < 1e-9);
  CHECK(truth->at("refined_correct_share").get<double>() >= 0.8);
  // From a moderate perturbation the refiner must move towards the truth.
  const nlohmann::json* moderate = FindCell(report, "all", "all", "perturbed_10deg_0.1d");
  REQUIRE(moderate != nullptr);
  CHECK(moderate->at("median_refined_adds_d").get<double>() < 0.5 * moderate->at("median_start_adds_d").get<double>());
  // The largest perturbation starts outside 0.1 d on every frame (0.4 d of translation alone).
  const nlohmann::json* far = FindCell(report, "all", "all", "perturbed_40deg_0.4d");
  REQUIRE(far != nullptr);
  CHECK(far->at("start_correct") == 0);
  CHECK(far->at("median_start_adds_d").get<double>() > 0.3);
  CHECK(FindCell(report, "tiny", "all", "previous_truth") != nullptr);
  // Every evaluated bin's frames add up to the family's.
  int binned = 0;
  for (const nlohmann::json& cell : report.at("cells")) {
    if (cell.at("family") == "all" && cell.at("visib_bin") != "all" && cell.at("start") == "truth") {
      binned += cell.at("frames").get<int>();
    }
  }
  CHECK(binned == truth->at("frames").get<int>());

  // Same benchmark, same options: the same report.
  CHECK(RunRrbench(command).out == run.out);
  // Markdown names the starts.
  const testing::CommandOutput markdown =
      RunRrbench("diagnose refiner --bench " + Quote(bench) + " --stride 2 --config " + Quote(config));
  CHECK_THAT(markdown.out, Catch::Contains("| all | constant_velocity |"));
}

TEST_CASE("rrbench diagnose refiner rejects bad input with one line and exit code 2", "[diagnose_command]") {
  testing::TemporaryDirectory directory;
  CHECK(RunRrbench("diagnose refiner --bench " + Quote(directory.path()) + " --stride 0").exit_code == 2);
  const testing::CommandOutput missing = RunRrbench("diagnose refiner --bench " + Quote(directory.path()));
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Catch::Contains("benchmark.json"));
  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"refiner", {{"no_such_option", 1}}}}, config);
  const testing::CommandOutput bad_config =
      RunRrbench("diagnose refiner --bench " + Quote(directory.path()) + " --config " + Quote(config));
  CHECK(bad_config.exit_code == 2);
}

}  // namespace
}  // namespace rrbench
