// `rrbench track` and `rrbench eval` killed at any moment leave each output file complete or
// absent (written to a temporary name and renamed), and an output location that cannot be
// written gives one line on stderr and exit code 2.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "dataset/bop/results_io.h"
#include "dataset/core/atomic_file.h"
#include "dataset/core/json_io.h"
#include "support/run_command.h"
#include "support/tiny_benchmark.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

// Runs rrbench with `arguments` and kills it with SIGKILL after `seconds` (if still running).
void RunKilledAfter(const std::string& arguments, double seconds) {
  const std::string command = "timeout -s KILL " + std::to_string(seconds) + " '" RRBENCH_BINARY "' " + arguments +
                              " >/dev/null 2>&1 </dev/null";
  const int status = std::system(command.c_str());
  (void)status;
}

// Every visible file in `out` reads completely; returns how many there are.
int CheckCompleteOrAbsent(const fs::path& out, int expected_rows) {
  int files = 0;
  if (!fs::exists(out)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (name[0] == '.') continue;  // a temporary of a write that was cut: never looks complete
    INFO(entry.path());
    ++files;
    const std::string extension = entry.path().extension().string();
    if (name == "results.jsonl") CHECK(ReadResultsJsonl(entry.path()).size() == static_cast<size_t>(expected_rows));
    if (name == "results_bop.csv") CHECK(ReadBopResultsCsv(entry.path()).size() == static_cast<size_t>(expected_rows));
    if (extension == ".json") CHECK_NOTHROW(ReadJsonFile(entry.path()));
    if (name == "scores.json") CHECK(ReadJsonFile(entry.path()).at("mean").at("frames") == expected_rows);
  }
  return files;
}

TEST_CASE("track and eval killed at any moment leave complete outputs or none", "[track_command][interrupted]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench);
  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"type", "poseonly"}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 96}}}}, config);
  const std::string track = "track --bench " + Quote(bench) + " --tracker poseonly --config " + Quote(config) + " --out ";
  int outcomes_with_results = 0;
  for (const double seconds : {0.05, 0.2, 0.5, 1.0, 2.0}) {
    const fs::path out = directory.path() / ("track_" + std::to_string(seconds));
    RunKilledAfter(track + Quote(out), seconds);
    CheckCompleteOrAbsent(out, 6);
    outcomes_with_results += fs::exists(out / "results.jsonl") ? 1 : 0;
  }
  const fs::path whole = directory.path() / "whole";
  REQUIRE(RunRrbench(track + Quote(whole)).exit_code == 0);
  const std::string eval = "eval --bench " + Quote(bench) + " --results " + Quote(whole / "results.jsonl") + " --out ";
  for (const double seconds : {0.02, 0.1, 0.3, 1.0}) {
    const fs::path out = directory.path() / ("eval_" + std::to_string(seconds));
    RunKilledAfter(eval + Quote(out), seconds);
    CheckCompleteOrAbsent(out, 6);
  }
  INFO("killed runs that had written results: " << outcomes_with_results);
  CHECK(CheckCompleteOrAbsent(whole, 6) >= 3);
}

TEST_CASE("An output location that cannot be written gives one line and exit 2", "[track_command][interrupted]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  testing::WriteTinyBenchmark(bench, 3);
  const fs::path config = directory.path() / "config.json";
  WriteJsonFile({{"type", "poseonly"}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 96}}}}, config);
  // A regular file where a folder should be: no user, root included, can write below it.
  const fs::path blocker = directory.path() / "a_file";
  WriteFileAtomically(blocker, "not a folder");
  const fs::path whole = directory.path() / "whole";
  REQUIRE(RunRrbench("track --bench " + Quote(bench) + " --tracker poseonly --config " + Quote(config) + " --out " +
                     Quote(whole)).exit_code == 0);
  for (const std::string& arguments :
       {"track --bench " + Quote(bench) + " --tracker poseonly --config " + Quote(config) + " --out " +
            Quote(blocker / "out"),
        "eval --bench " + Quote(bench) + " --results " + Quote(whole / "results.jsonl") + " --out " +
            Quote(blocker / "out"),
        "generate --preset mini --out " + Quote(blocker / "out")}) {
    INFO(arguments);
    const testing::CommandOutput run = RunRrbench(arguments);
    INFO(run.err);
    CHECK(run.exit_code == 2);
    REQUIRE(!run.err.empty());
    CHECK(run.err.find('\n') == run.err.size() - 1);
    CHECK_THAT(run.err, Catch::Contains("a_file"));
  }
}

}  // namespace
}  // namespace rrbench
