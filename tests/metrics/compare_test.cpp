#include "metrics/compare.h"

#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"

namespace rrbench::metrics {
namespace {

nlohmann::json Scores(double adds_ar, double delay) {
  return nlohmann::json::parse(R"({"method": "m", "options": {"visib_threshold": 0.1},
    "mean": {"adds_ar": )" + std::to_string(adds_ar) + R"(, "frames": 10, "fps": null},
    "events": {"all": {"median_delay": )" + std::to_string(delay) + R"(}, "outcomes": [{"delay": 3}]},
    "runtime": {"all": {"mean_total_ms": 18.0}}})");
}

TEST_CASE("Identical scores compare equal, and options, runtime and outcomes are not scores", "[compare]") {
  const Comparison comparison = CompareScores(Scores(73.5, 2.0), Scores(73.5, 2.0), CompareOptions{});
  CHECK(comparison.beyond == 0);
  REQUIRE(comparison.scores.size() == 4);  // mean.adds_ar, mean.frames, mean.fps, events.all.median_delay
  CHECK(comparison.scores[0].key == "events.all.median_delay");  // in key order
  CHECK(comparison.scores[1].key == "mean.adds_ar");
  CHECK(ComparisonToMarkdown(comparison, CompareOptions{}, false).find("0 beyond tolerance") != std::string::npos);
}

TEST_CASE("A change beyond the tolerance is reported, within it is not", "[compare]") {
  CompareOptions options;
  options.tolerance = 0.5;
  CHECK(CompareScores(Scores(73.5, 2.0), Scores(73.1, 2.0), options).beyond == 0);
  const Comparison worse = CompareScores(Scores(73.5, 2.0), Scores(72.9, 2.0), options);
  CHECK(worse.beyond == 1);
  const std::string markdown = ComparisonToMarkdown(worse, options, false);
  CHECK(markdown.find("| mean.adds_ar | 73.500 | 72.900 | -0.600 | **beyond** |") != std::string::npos);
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
  CHECK(comparison.beyond == 3);
  CompareOptions bad;
  bad.tolerance = -1;
  CHECK_THROWS_AS(CompareScores(current, current, bad), InputError);
}

}  // namespace
}  // namespace rrbench::metrics
