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

// Writes the tiny benchmark (6 frames) to `folder`/bench and a small pose-only config beside
// it; returns the track command line up to its --out.
std::string WriteTinyTrackSetup(const fs::path& folder) {
  testing::WriteTinyBenchmark(folder / "bench");
  const fs::path config = folder / "config.json";
  WriteJsonFile({{"type", "poseonly"}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 96}}}}, config);
  return "track --bench " + Quote(folder / "bench") + " --tracker poseonly --config " + Quote(config) + " --out ";
}

TEST_CASE("track and eval killed at any moment leave complete outputs or none", "[track_command][interrupted]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  const std::string track = WriteTinyTrackSetup(directory.path());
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

// Runs rrbench with `arguments` as if its disk were full after `kilobytes`: the file size limit
// (RLIMIT_FSIZE) makes every write past it fail with EFBIG, SIGXFSZ ignored. stderr goes
// through a pipe, which the limit does not cover, so that the error line itself is kept.
testing::CommandOutput RunWithFullDisk(const std::string& arguments, const fs::path& scratch, int kilobytes) {
  const fs::path script = scratch / "full_disk.sh";
  const fs::path stderr_file = scratch / "stderr";
  WriteFileAtomically(script, "set -o pipefail\n( ulimit -f " + std::to_string(kilobytes) + "; trap '' XFSZ; exec '" +
                                  RRBENCH_BINARY + "' " + arguments + " 2>&1 >/dev/null </dev/null ) | cat >" +
                                  Quote(stderr_file) + "\n");
  const int status = std::system(("bash " + Quote(script)).c_str());
  testing::CommandOutput result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.err = ReadFileToString(stderr_file);
  return result;
}

// Issue 16 item 7: a full output location gives one clear line, exit code 2, and leaves no file
// half-written: each output is complete or absent, and no temporary stays behind.
TEST_CASE("A full disk gives one line and exit 2, and leaves no half-written file", "[track_command][interrupted]") {
  testing::TemporaryDirectory directory;
  const fs::path bench = directory.path() / "bench";
  const std::string track = WriteTinyTrackSetup(directory.path());
  const fs::path whole = directory.path() / "whole";
  REQUIRE(RunRrbench(track + Quote(whole)).exit_code == 0);
  const std::string eval = "eval --bench " + Quote(bench) + " --results " + Quote(whole / "results.jsonl") + " --out ";
  const testing::TemporaryDirectory scratch;
  int index = 0;
  for (const std::string& command : {track, eval, std::string("generate --preset mini --out ")}) {
    // 0 KB: the disk is full from the start (the writability probe fails before any work);
    // 1 KB: it fills up on the way (the tiny outputs are a few KB).
    for (const int kilobytes : {0, 1}) {
      const fs::path out = directory.path() / ("full_" + std::to_string(index++));
      const testing::CommandOutput run = RunWithFullDisk(command + Quote(out), scratch.path(), kilobytes);
      INFO(command << " with " << kilobytes << " KB: " << run.err);
      CHECK(run.exit_code == 2);
      // The last line is the error, naming the file that could not be written.
      const std::string trimmed = run.err.substr(0, run.err.find_last_not_of('\n') + 1);
      const std::string last = trimmed.substr(trimmed.find_last_of('\n') + 1);
      CHECK_THAT(last, Catch::StartsWith("rrbench: " + out.string()) &&
                           (Catch::Contains(kilobytes == 0 ? "a folder that can be written (read-only or full?)"
                                                           : "cannot write the file (disk full?)")));
      for (const auto& entry : fs::recursive_directory_iterator(out)) {
        INFO(entry.path());
        CHECK(entry.path().filename().string().find(".tmp.") == std::string::npos);
      }
      if (command != "generate --preset mini --out ") CheckCompleteOrAbsent(out, 6);
    }
  }
}

}  // namespace
}  // namespace rrbench
