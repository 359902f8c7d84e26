#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rrbench::metrics {

/// How two scores.json files are compared.
struct CompareOptions {
  /// Largest accepted |current - baseline| of a score, in its own unit (percentage points for
  /// scores, frames for delays, counts for frames and events).
  double tolerance = 0.1;
  /// When true, timing (FPS, and the milliseconds of `runtime`) enters the verdict too; it
  /// varies between two runs of the same build, so by default it is left out.
  bool timing = false;
  /// Largest accepted relative change of a timing: a timing is beyond when
  /// |current - baseline| > timing_tolerance * |baseline| + tolerance (the absolute margin keeps
  /// sub-millisecond module times, whose jitter is large relative to them, from failing).
  double timing_tolerance = 0.5;
  /// When true only a change for the worse beyond the tolerance fails (lower is better for
  /// delays, `missing`, the state-honesty failure rates and milliseconds; higher for
  /// everything else, FPS included); otherwise any change does.
  bool regressions_only = false;
  void Check() const;  ///< throws InputError unless both tolerances are finite and >= 0
};

/// One number present in either file. A score missing from one file, or null (no data) in one
/// and a number in the other, is beyond tolerance (when it is compared).
struct ScoreDifference {
  std::string key;  ///< JSON path, e.g. "families.franka.adds_ar"
  std::optional<double> baseline;
  std::optional<double> current;
  /// A timing (FPS, Hz, milliseconds, seconds), recognised by its key: `fps`, or a key or
  /// enclosing object ending in `_fps`, `_hz`, `_ms`, `_s` or `_seconds`.
  bool timing = false;
  /// False for timing left out of the verdict (CompareOptions::timing false).
  bool compared = true;
  /// For a row of an event group (`events.*`, `recovery_funnel.*`): the `events` count of the
  /// group it belongs to, in each file.
  std::optional<int> baseline_events;
  std::optional<int> current_events;
  bool beyond = false;
};

struct Comparison {
  /// Every score and timing, in the baseline's key order, then the current file's new keys.
  std::vector<ScoreDifference> scores;
  int compared = 0;          ///< rows that entered the verdict
  int timing_left_out = 0;   ///< timing rows not compared
  int beyond = 0;            ///< compared rows beyond tolerance
  /// Compared rows by top-level section ("mean", "events", ...).
  std::map<std::string, int> compared_by_section;
};

/// Reads a scores.json for comparison; throws InputError naming the file when it is missing,
/// malformed, or not a scores.json (an object with a `mean` object).
nlohmann::json ReadScoresForComparison(const std::filesystem::path& path);

/// Compares every number of two scores.json documents except those that are not scores of the
/// method (`options`, `diagnostics`, `units`, per-event `outcomes`, names, file names, and the
/// frame counts of `runtime`). Timing is listed, and compared only when `options.timing`.
Comparison CompareScores(const nlohmann::json& baseline, const nlohmann::json& current, const CompareOptions& options);

/// A Markdown report: a summary (how many scores were compared, by section; how many timings
/// were left out or compared), then a table of the rows beyond tolerance, then (when `all` is
/// true, or nothing is beyond) a table of every compared row; with `all`, timing left out too,
/// marked "not compared". Rows of event groups show the group's event count.
std::string ComparisonToMarkdown(const Comparison& comparison, const CompareOptions& options, bool all);

/// The same as JSON: options, counts, `compared_by_section` and every row.
nlohmann::ordered_json ComparisonToJson(const Comparison& comparison, const CompareOptions& options);

}  // namespace rrbench::metrics
