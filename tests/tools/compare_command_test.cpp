// rrbench compare as CI uses it: timing out of the verdict by default, a real drop still fails.
#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "dataset/core/atomic_file.h"
#include "dataset/core/json_io.h"
#include "support/run_command.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;
using testing::Quote;
using testing::RunRrbench;

// A scores.json laid out as `rrbench eval` writes it (metrics/scores_json.cpp), cut down to one
// family, one object, two event groups, a recovery funnel and a runtime section.
nlohmann::json Scores(double adds_ar, double fps, double total_ms) {
  return nlohmann::json::parse(R"({
    "method": "rrtrack", "units": "scores in percent, fps in Hz, delay in frames",
    "options": {"visib_threshold": 0.1, "auc_method": "exact", "event_window": 10},
    "mean": {"frames": 4995, "missing": 2382, "adds_ar": )" + std::to_string(adds_ar) + R"(,
             "add_ar": 23.28, "fps": )" + std::to_string(fps) + R"(},
    "families": {"dingo": {"frames": 4995, "missing": 2382, "adds_ar": )" + std::to_string(adds_ar) + R"(,
                           "add_ar": 23.28, "fps": )" + std::to_string(fps) + R"(, "timed_frames": 6456}},
    "objects": {"11": {"name": "dingo_black", "family": "dingo", "frames": 920, "adds_ar": 24.13}},
    "events": {"all": {"events": 19, "successes": 3, "success_rate": 15.79, "post_adds": 40.0,
                       "median_delay": 4.0},
               "kinds": {"full_occlusion": {"events": 14, "successes": 2, "success_rate": 14.29,
                                            "post_adds": 35.0, "median_delay": 5.0}},
               "outcomes": [{"delay": 4, "success": true}]},
    "recovery_funnel": {"all": {"events": 19, "with_work": 17, "region": 17, "accepted_correct": 3},
                        "outcomes": [{"region": true}]},
    "state_honesty": {"mean": {"frames": 6456, "ghost_rate": 11.16, "silent_failure_rate": 31.38}},
    "runtime": {"all": {"frames": 6441, "mean_total_ms": )" + std::to_string(total_ms) + R"(,
                        "mean_module_ms": {"refine": 21.2, "appearance": 0.0007}}},
    "diagnostics": {"results_read": 6456},
    "signature": "74f0be031c280582", "frame_errors": "frame_errors.74f0be031c280582.csv"})");
}

struct Files {
  testing::TemporaryDirectory dir;
  fs::path Write(const std::string& name, const nlohmann::json& scores) {
    WriteJsonFile(scores, dir.path() / name);
    return dir.path() / name;
  }
};

std::string Compare(const fs::path& baseline, const fs::path& current) {
  return "compare " + Quote(baseline) + " " + Quote(current);
}

TEST_CASE("compare: two runs that differ only in timing pass, and the timing is listed with --all",
          "[compare]") {
  Files files;
  const fs::path a = files.Write("a.json", Scores(28.93, 20.29, 49.0));
  nlohmann::json rerun = Scores(28.93, 14.1, 70.3);  // a loaded machine: 30 % slower
  rerun["runtime"]["all"]["mean_module_ms"]["appearance"] = 0.0031;
  const fs::path b = files.Write("b.json", rerun);

  const auto same_build = RunRrbench(Compare(a, b));
  INFO(same_build.out << same_build.err);
  CHECK(same_build.exit_code == 0);
  CHECK_THAT(same_build.out, Catch::Contains("0 beyond tolerance") &&
                                 Catch::Contains("5 timing values (FPS, ms) left out of the verdict"));
  CHECK_THAT(same_build.out, !Catch::Contains("| mean.fps |"));  // left out, listed only with --all

  const auto all = RunRrbench(Compare(a, b) + " --all");
  CHECK(all.exit_code == 0);
  CHECK_THAT(all.out, Catch::Contains("| mean.fps |  | 20.290 | 14.100 | -6.190 (-30.5 %) | not compared (timing) |"));
  CHECK_THAT(all.out, Catch::Contains("| runtime.all.mean_module_ms.refine |"));
  CHECK_THAT(all.out, !Catch::Contains("runtime.all.frames"));  // the frames timed are no timing
  // Which scores were compared, and how many events each event row holds.
  CHECK_THAT(all.out, Catch::Contains("Compared by section: events 10, families 5, mean 4, objects 2, "
                                      "recovery_funnel 4, state_honesty 3."));
  CHECK_THAT(all.out, Catch::Contains("| events.kinds.full_occlusion.success_rate | 14 | 14.290 | 14.290 |"));
  CHECK_THAT(all.out, Catch::Contains("| recovery_funnel.all.region | 19 | 17.000 | 17.000 |"));

  const auto json = RunRrbench(Compare(a, b) + " --json");
  REQUIRE(json.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(json.out);
  CHECK(report["compared"] == 28);
  CHECK(report["timing_left_out"] == 5);
  CHECK(report["compared_by_section"]["events"] == 10);
  int timing_rows = 0;
  for (const nlohmann::json& row : report["scores"]) {
    if (row["kind"] == "timing") {
      ++timing_rows;
      CHECK(row["compared"] == false);
    }
    if (row["score"] == "events.all.median_delay") CHECK(row["events"] == nlohmann::json{{"baseline", 19}, {"current", 19}});
    if (row["score"] == "mean.adds_ar") CHECK_FALSE(row.contains("events"));
  }
  CHECK(timing_rows == 5);
}

TEST_CASE("compare --timing: a large relative change fails, a small one passes", "[compare]") {
  Files files;
  const fs::path a = files.Write("a.json", Scores(28.93, 20.0, 49.0));
  nlohmann::json small = Scores(28.93, 17.0, 58.0);  // -15 % FPS, +18 % ms
  small["runtime"]["all"]["mean_module_ms"]["appearance"] = 0.0031;  // +340 %, but 2.4 µs: jitter
  const fs::path b_small = files.Write("small.json", small);
  const fs::path b_large = files.Write("large.json", Scores(28.93, 8.0, 49.0));  // -60 % FPS

  const auto passes = RunRrbench(Compare(a, b_small) + " --timing");
  INFO(passes.out << passes.err);
  CHECK(passes.exit_code == 0);
  CHECK_THAT(passes.out, Catch::Contains("33 scores compared (5 of them timing)") &&
                             Catch::Contains("exceeds 0.5 × |baseline| + 0.1"));
  const auto fails = RunRrbench(Compare(a, b_large) + " --timing");
  CHECK(fails.exit_code == 1);
  CHECK_THAT(fails.out, Catch::Contains("| mean.fps |  | 20.000 | 8.000 | -12.000 (-60.0 %) | **beyond** |") &&
                            Catch::Contains("| families.dingo.fps |"));
  CHECK(RunRrbench(Compare(a, b_small) + " --timing --timing-tolerance 0.1").exit_code == 1);
  // Faster is no regression; slower is.
  CHECK(RunRrbench(Compare(b_large, a) + " --timing --regressions-only").exit_code == 0);
  CHECK(RunRrbench(Compare(a, b_large) + " --timing --regressions-only").exit_code == 1);
  // Without --timing the same 60 % drop in FPS does not fail.
  CHECK(RunRrbench(Compare(a, b_large)).exit_code == 0);
}

TEST_CASE("compare: a real drop in a score fails, also with --regressions-only", "[compare]") {
  Files files;
  const fs::path a = files.Write("a.json", Scores(28.93, 20.0, 49.0));
  const fs::path worse = files.Write("worse.json", Scores(27.93, 20.0, 49.0));
  const fs::path better = files.Write("better.json", Scores(29.93, 20.0, 49.0));

  const auto drop = RunRrbench(Compare(a, worse) + " --out " + Quote(files.dir.path() / "diff.md"));
  CHECK(drop.exit_code == 1);
  CHECK_THAT(drop.out, Catch::Contains("2 beyond tolerance 0.1") &&
                           Catch::Contains("| mean.adds_ar |  | 28.930 | 27.930 | -1.000 | **beyond** |"));
  CHECK(ReadFileToString(files.dir.path() / "diff.md") == drop.out);
  CHECK(RunRrbench(Compare(a, worse) + " --tolerance 1.5").exit_code == 0);
  CHECK(RunRrbench(Compare(a, better)).exit_code == 1);  // any change fails by default
  CHECK(RunRrbench(Compare(a, better) + " --regressions-only").exit_code == 0);
  CHECK(RunRrbench(Compare(a, worse) + " --regressions-only").exit_code == 1);

  // Event rows: a longer delay and a higher ghost rate are regressions, the reverse is not.
  nlohmann::json slower_recovery = Scores(28.93, 20.0, 49.0);
  slower_recovery["events"]["all"]["median_delay"] = 6.0;
  slower_recovery["state_honesty"]["mean"]["ghost_rate"] = 15.0;
  const fs::path late = files.Write("late.json", slower_recovery);
  const auto regression = RunRrbench(Compare(a, late) + " --regressions-only");
  CHECK(regression.exit_code == 1);
  CHECK_THAT(regression.out, Catch::Contains("| events.all.median_delay | 19 | 4.000 | 6.000 | +2.000 | **beyond** |") &&
                                 Catch::Contains("| state_honesty.mean.ghost_rate |  | 11.160 | 15.000 |"));
  CHECK(RunRrbench(Compare(late, a) + " --regressions-only").exit_code == 0);
}

TEST_CASE("compare: a missing, malformed or foreign file exits 2 with one line naming it", "[compare]") {
  Files files;
  const fs::path a = files.Write("a.json", Scores(28.93, 20.0, 49.0));
  WriteFileAtomically(files.dir.path() / "broken.json", "{\"mean\": {\"adds_ar\": 1.0,");
  WriteFileAtomically(files.dir.path() / "list.json", "[1, 2, 3]\n");
  for (const std::string name : {"missing.json", "broken.json", "list.json"}) {
    const fs::path bad = files.dir.path() / name;
    for (const std::string& arguments : {Compare(a, bad), Compare(bad, a)}) {
      const auto output = RunRrbench(arguments);
      INFO(arguments << "\n" << output.err);
      CHECK(output.exit_code == 2);
      CHECK(output.out.empty());
      CHECK_THAT(output.err, Catch::Contains(bad.string()));
      CHECK(std::count(output.err.begin(), output.err.end(), '\n') == 1);
    }
  }
  CHECK(RunRrbench(Compare(a, a) + " --timing --timing-tolerance -0.5").exit_code == 2);
  CHECK(RunRrbench(Compare(a, a) + " --timing-tolerance 0.3").exit_code == 2);  // needs --timing
  CHECK(RunRrbench(Compare(a, a) + " --tolerance -1").exit_code == 2);
}

}  // namespace
}  // namespace rrbench
