#include "metrics/compare.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "dataset/core/input_error.h"

namespace rrbench::metrics {
namespace {

nlohmann::json Scores(double adds_ar, double delay) {
  return nlohmann::json::parse(R"({"method": "m", "options": {"visib_threshold": 0.1},
    "mean": {"adds_ar": )" + std::to_string(adds_ar) + R"(, "frames": 10, "fps": null},
    "events": {"all": {"median_delay": )" + std::to_string(delay) + R"(}, "outcomes": [{"delay": 3}]},
    "runtime": {"all": {"mean_total_ms": 18.0}}})");
}

TEST_CASE("Identical scores compare equal, options and outcomes are not scores, timing is left out", "[compare]") {
  const Comparison comparison = CompareScores(Scores(73.5, 2.0), Scores(73.5, 2.0), CompareOptions{});
  CHECK(comparison.beyond == 0);
  // events.all.median_delay, mean.adds_ar, mean.fps, mean.frames, runtime.all.mean_total_ms
  REQUIRE(comparison.scores.size() == 5);
  CHECK(comparison.scores[0].key == "events.all.median_delay");  // in key order
  CHECK(comparison.scores[1].key == "mean.adds_ar");
  CHECK(comparison.compared == 3);
  CHECK(comparison.timing_left_out == 2);
  CHECK(comparison.scores[2].timing);
  CHECK_FALSE(comparison.scores[2].compared);
  CHECK(comparison.scores[4].key == "runtime.all.mean_total_ms");
  CHECK(comparison.scores[4].timing);
  CHECK(comparison.compared_by_section == std::map<std::string, int>{{"events", 1}, {"mean", 2}});
  CHECK(ComparisonToMarkdown(comparison, CompareOptions{}, false).find("0 beyond tolerance") != std::string::npos);
}

TEST_CASE("A change beyond the tolerance is reported, within it is not", "[compare]") {
  CompareOptions options;
  options.tolerance = 0.5;
  CHECK(CompareScores(Scores(73.5, 2.0), Scores(73.1, 2.0), options).beyond == 0);
  const Comparison worse = CompareScores(Scores(73.5, 2.0), Scores(72.9, 2.0), options);
  CHECK(worse.beyond == 1);
  const std::string markdown = ComparisonToMarkdown(worse, options, false);
  CHECK(markdown.find("| mean.adds_ar |  | 73.500 | 72.900 | -0.600 | **beyond** |") != std::string::npos);
  // An improvement fails too unless only regressions count.
  CHECK(CompareScores(Scores(73.5, 2.0), Scores(74.5, 2.0), options).beyond == 1);
  options.regressions_only = true;
  CHECK(CompareScores(Scores(73.5, 2.0), Scores(74.5, 2.0), options).beyond == 0);
  // A longer delay is a regression, a shorter one is not.
  CHECK(CompareScores(Scores(73.5, 2.0), Scores(73.5, 3.0), options).beyond == 1);
  CHECK(CompareScores(Scores(73.5, 2.0), Scores(73.5, 1.0), options).beyond == 0);
}

TEST_CASE("A score missing on one side, or null against a number, is beyond tolerance", "[compare]") {
  nlohmann::json current = Scores(73.5, 2.0);
  current["mean"].erase("frames");
  current["mean"]["fps"] = 55.2;
  current["mean"]["add_ar"] = 55.1;
  const Comparison comparison = CompareScores(Scores(73.5, 2.0), current, CompareOptions{});
  CHECK(comparison.beyond == 2);  // the FPS (null against 55.2) is timing, left out
  CompareOptions timing;
  timing.timing = true;
  CHECK(CompareScores(Scores(73.5, 2.0), current, timing).beyond == 3);
  CompareOptions bad;
  bad.tolerance = -1;
  CHECK_THROWS_AS(CompareScores(current, current, bad), InputError);
  bad = CompareOptions{};
  bad.timing_tolerance = std::nan("");
  CHECK_THROWS_AS(CompareScores(current, current, bad), InputError);
}

TEST_CASE("Timing is told by its key, compared relative to the baseline, milliseconds lower is better",
          "[compare]") {
  const nlohmann::json baseline = nlohmann::json::parse(R"({
    "families": {"robot_ms": {"adds_ar": 50.0, "fps": 20.0}},
    "events": {"kinds": {"fps": {"events": 7, "success_rate": 40.0}}},
    "bench": {"total_s": 10.0, "frames": 300},
    "runtime": {"all": {"frames": 100, "mean_total_ms": 40.0, "mean_module_ms": {"refine": 0.002}}}})");
  const Comparison same = CompareScores(baseline, baseline, CompareOptions{});
  std::map<std::string, bool> timing;
  for (const ScoreDifference& d : same.scores) timing[d.key] = d.timing;
  CHECK(timing == std::map<std::string, bool>{{"bench.frames", false},
                                              {"bench.total_s", true},
                                              {"events.kinds.fps.events", false},  // a kind named "fps"
                                              {"events.kinds.fps.success_rate", false},
                                              {"families.robot_ms.adds_ar", false},  // a family named "robot_ms"
                                              {"families.robot_ms.fps", true},
                                              {"runtime.all.mean_module_ms.refine", true},
                                              {"runtime.all.mean_total_ms", true}});
  for (const ScoreDifference& d : same.scores) {
    CHECK((d.key.rfind("events.", 0) == 0 ? d.baseline_events == 7 && d.current_events == 7
                                          : !d.baseline_events && !d.current_events));
  }

  CompareOptions options;
  options.timing = true;
  options.timing_tolerance = 0.25;
  options.regressions_only = true;
  nlohmann::json current = baseline;
  current["runtime"]["all"]["mean_total_ms"] = 49.0;                   // +22.5 %: within 25 % + 0.1
  current["runtime"]["all"]["mean_module_ms"]["refine"] = 0.009;       // +350 %, but within the margin
  current["families"]["robot_ms"]["fps"] = 30.0;                      // faster
  CHECK(CompareScores(baseline, current, options).beyond == 0);
  current["runtime"]["all"]["mean_total_ms"] = 50.2;                   // +25.5 %: slower beyond
  const Comparison slower = CompareScores(baseline, current, options);
  REQUIRE(slower.beyond == 1);
  current["runtime"]["all"]["mean_total_ms"] = 20.0;                   // faster
  current["families"]["robot_ms"]["fps"] = 14.0;                      // -30 %: slower beyond
  CHECK(CompareScores(baseline, current, options).beyond == 1);
  options.regressions_only = false;
  CHECK(CompareScores(baseline, current, options).beyond == 2);       // 40 -> 20 ms counts too
}

}  // namespace
}  // namespace rrbench::metrics
