#include "tracker/rrtrack/adaptive_threshold.h"

#include <catch2/catch.hpp>

#include "dataset/core/random.h"

namespace rrbench {
namespace {

TEST_CASE("EmaMad gives the default until warmed up, then mean -/+ k deviations", "[adaptive_threshold]") {
  ThresholdRule rule;
  rule.k = 2.0;
  rule.default_value = 0.4;
  rule.min_value = 0.1;
  rule.max_value = 0.95;
  EmaMad statistic(0.1, 5);
  for (int i = 0; i < 4; ++i) statistic.Update(0.8);
  CHECK_FALSE(statistic.warmed_up());
  CHECK(statistic.Lower(rule) == 0.4);
  CHECK(statistic.Upper(rule) == 0.4);
  statistic.Update(0.8);
  REQUIRE(statistic.warmed_up());
  // A constant signal has no deviation: both thresholds sit on it.
  CHECK(statistic.mean() == Approx(0.8));
  CHECK(statistic.deviation() == Approx(0.0).margin(1e-12));
  CHECK(statistic.Lower(rule) == Approx(0.8));
  // Without adaptation (the ablation) the default holds.
  CHECK(statistic.Lower(rule, false) == 0.4);
}

TEST_CASE("EmaMad follows a noisy signal and clamps its thresholds", "[adaptive_threshold]") {
  Rng rng(3);
  EmaMad statistic(0.05, 10);
  for (int i = 0; i < 2000; ++i) statistic.Update(0.9 + 0.02 * rng.Normal());
  // The mean absolute deviation of a normal is sigma * sqrt(2 / pi) = 0.016.
  CHECK(statistic.mean() == Approx(0.9).margin(0.01));
  CHECK(statistic.deviation() == Approx(0.016).margin(0.004));
  ThresholdRule rule;
  rule.k = 3.0;
  rule.default_value = 0.5;
  rule.min_value = 0.2;
  rule.max_value = 0.88;
  CHECK(statistic.Lower(rule) == Approx(statistic.mean() - 3.0 * statistic.deviation()));
  CHECK(statistic.Upper(rule) == 0.88);  // clamped
  rule.k = 100.0;
  CHECK(statistic.Lower(rule) == 0.2);  // clamped

  // It adapts: after the signal drops, the lower threshold follows it down.
  const double before = statistic.Lower(ThresholdRule{3.0, 0.5, 0.0, 1.0});
  for (int i = 0; i < 200; ++i) statistic.Update(0.6 + 0.02 * rng.Normal());
  CHECK(statistic.Lower(ThresholdRule{3.0, 0.5, 0.0, 1.0}) < before - 0.2);
}

TEST_CASE("EmaMad ignores non-finite samples", "[adaptive_threshold]") {
  EmaMad statistic(0.5, 1);
  statistic.Update(std::nan(""));
  CHECK(statistic.samples() == 0);
  statistic.Update(0.3);
  CHECK(statistic.mean() == 0.3);
}

TEST_CASE("ThresholdRule reads JSON over defaults and rejects bad input", "[adaptive_threshold]") {
  const ThresholdRule defaults{2.0, 0.5, 0.1, 0.9};
  const ThresholdRule rule = ThresholdRule::FromJson({{"k", 4.0}}, "config.json", defaults);
  CHECK(rule.k == 4.0);
  CHECK(rule.default_value == 0.5);
  CHECK(ThresholdRule::FromJson(rule.ToJson(), "round trip", defaults).ToJson() == rule.ToJson());
  CHECK_THROWS_WITH(ThresholdRule::FromJson({{"kk", 1.0}}, "config.json", defaults), Catch::Contains("kk"));
  CHECK_THROWS_WITH(ThresholdRule::FromJson({{"default_value", 2.0}}, "config.json", defaults),
                    Catch::Contains("default_value"));
  CHECK_THROWS_WITH(ThresholdRule::FromJson({{"k", -1.0}}, "config.json", defaults), Catch::Contains("k"));
}

}  // namespace
}  // namespace rrbench
