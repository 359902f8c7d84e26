#include "metrics/compare.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench::metrics {

namespace {

bool Skipped(const std::string& key) {
  static const std::set<std::string> kSkipped = {"options", "diagnostics", "units", "outcomes",
                                                 "signature", "frame_errors", "scoring_context", "method",
                                                 "name", "family"};
  return kSkipped.count(key) > 0;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool IsDurationName(const std::string& key) {
  return EndsWith(key, "_ms") || EndsWith(key, "_s") || EndsWith(key, "_seconds");
}

// A key that names a timing: FPS or Hz, or a duration in milliseconds or seconds.
bool IsTimingName(const std::string& key) {
  return key == "fps" || EndsWith(key, "_fps") || EndsWith(key, "_hz") || IsDurationName(key);
}

// Objects whose keys are names chosen by the user (a family "x_ms" is no timing).
bool KeyedByName(const std::string& key) { return key == "families" || key == "objects" || key == "kinds"; }

struct Leaf {
  std::optional<double> value;
  bool timing = false;
  bool duration = false;  // a timing in ms or s (lower is better), not a rate
  std::optional<int> events;
};

struct Context {
  std::string path;
  std::string key;  // the last component of path
  bool in_runtime = false;
  bool timing = false;
  bool duration = false;
};

// Every number (or null) under `value`, by dotted path, in document order.
void Flatten(const nlohmann::json& value, const Context& context, const std::optional<int>& events,
             std::vector<std::string>& order, std::map<std::string, Leaf>& out) {
  if (value.is_object()) {
    // The members of an event group (events.all, recovery_funnel.families.x, ...) carry its count.
    std::optional<int> group_events;
    if (value.contains("events") && value.at("events").is_number()) group_events = value.at("events").get<int>();
    for (const auto& item : value.items()) {
      if (Skipped(item.key())) continue;
      Context child = context;
      child.path = context.path.empty() ? item.key() : context.path + "." + item.key();
      child.key = item.key();
      if (context.path.empty() && item.key() == "runtime") child.in_runtime = true;
      const bool named = KeyedByName(context.key);
      child.timing = context.timing || (!named && IsTimingName(item.key()));
      child.duration = context.duration || (!named && IsDurationName(item.key()));
      Flatten(item.value(), child, group_events, order, out);
    }
  } else if (value.is_number() || value.is_null()) {
    // runtime holds timings and the frame counts they were measured on; only the timings count.
    if (context.in_runtime && !context.timing) return;
    if (!out.count(context.path)) order.push_back(context.path);
    Leaf& leaf = out[context.path];
    leaf.value = value.is_number() ? std::optional<double>(value.get<double>()) : std::nullopt;
    leaf.timing = context.timing;
    leaf.duration = context.duration;
    leaf.events = events;
  }
}

bool LowerIsBetter(const std::string& key, bool duration) {
  if (duration) return true;
  const std::string last = key.substr(key.rfind('.') + 1);
  static const std::set<std::string> kLower = {"median_delay",        "missing",    "median_detection_delay",
                                               "silent_failure_rate", "ghost_rate", "false_loss_rate",
                                               "correct_lost",        "wrong_confident", "absent_confident"};
  return kLower.count(last) > 0;
}

std::string Format(const char* format, double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string Cell(const std::optional<double>& value) { return value ? Format("%.3f", *value) : "–"; }

std::string EventsCell(const ScoreDifference& d) {
  if (!d.baseline_events && !d.current_events) return "";
  const auto text = [](const std::optional<int>& n) { return n ? std::to_string(*n) : std::string("–"); };
  if (d.baseline_events == d.current_events) return text(d.baseline_events);
  return text(d.baseline_events) + " → " + text(d.current_events);
}

nlohmann::ordered_json Optional(const std::optional<double>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

void CompareOptions::Check() const {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) throw InputError("", "--tolerance", "a finite number >= 0");
  if (!(timing_tolerance >= 0.0) || !std::isfinite(timing_tolerance)) {
    throw InputError("", "--timing-tolerance", "a finite fraction >= 0 (0.5 = 50 %)");
  }
}

nlohmann::json ReadScoresForComparison(const std::filesystem::path& path) {
  nlohmann::json document = ReadJsonFile(path);
  if (!document.is_object() || !document.contains("mean") || !document.at("mean").is_object()) {
    throw InputError(path.string(), "mean", "an object (a scores.json written by rrbench eval)");
  }
  return document;
}

Comparison CompareScores(const nlohmann::json& baseline, const nlohmann::json& current, const CompareOptions& options) {
  options.Check();
  std::vector<std::string> order, current_order;
  std::map<std::string, Leaf> base_leaves, current_leaves;
  Flatten(baseline, Context{}, std::nullopt, order, base_leaves);
  Flatten(current, Context{}, std::nullopt, current_order, current_leaves);
  for (const std::string& key : current_order) {
    if (!base_leaves.count(key)) order.push_back(key);
  }
  Comparison comparison;
  for (const std::string& key : order) {
    ScoreDifference difference;
    difference.key = key;
    const bool in_base = base_leaves.count(key), in_current = current_leaves.count(key);
    const Leaf& any = in_base ? base_leaves.at(key) : current_leaves.at(key);
    difference.timing = any.timing;
    difference.compared = !any.timing || options.timing;
    if (in_base) {
      difference.baseline = base_leaves.at(key).value;
      difference.baseline_events = base_leaves.at(key).events;
    }
    if (in_current) {
      difference.current = current_leaves.at(key).value;
      difference.current_events = current_leaves.at(key).events;
    }
    if (!difference.compared) {
      ++comparison.timing_left_out;
    } else {
      if (!in_base || !in_current || difference.baseline.has_value() != difference.current.has_value()) {
        difference.beyond = true;
      } else if (difference.baseline) {
        const double delta = *difference.current - *difference.baseline;
        const double worse = LowerIsBetter(key, any.duration) ? delta : -delta;
        const double limit = difference.timing
                                 ? options.timing_tolerance * std::abs(*difference.baseline) + options.tolerance
                                 : options.tolerance;
        difference.beyond = options.regressions_only ? worse > limit : std::abs(delta) > limit;
      }
      ++comparison.compared;
      ++comparison.compared_by_section[key.substr(0, key.find('.'))];
      comparison.beyond += difference.beyond;
    }
    comparison.scores.push_back(difference);
  }
  return comparison;
}

std::string ComparisonToMarkdown(const Comparison& comparison, const CompareOptions& options, bool all) {
  int timing_compared = 0;
  for (const ScoreDifference& d : comparison.scores) timing_compared += d.timing && d.compared;
  std::string text = "## Score comparison\n\n" + std::to_string(comparison.compared) + " scores compared";
  if (timing_compared > 0) text += " (" + std::to_string(timing_compared) + " of them timing)";
  text += ", " + std::to_string(comparison.beyond) + " beyond tolerance " + Format("%g", options.tolerance) +
          (options.regressions_only ? " (regressions only)" : "") + ".\n";
  if (!comparison.compared_by_section.empty()) {
    text += "Compared by section:";
    bool first = true;
    for (const auto& [section, count] : comparison.compared_by_section) {
      text += std::string(first ? " " : ", ") + section + " " + std::to_string(count);
      first = false;
    }
    text += ".\n";
  }
  if (options.timing) {
    text += "Timing (FPS, ms) compared: beyond when the change exceeds " + Format("%g", options.timing_tolerance) +
            " × |baseline| + " + Format("%g", options.tolerance) + ".\n";
  } else {
    text += std::to_string(comparison.timing_left_out) +
            " timing values (FPS, ms) left out of the verdict (`--timing` compares them" +
            (all ? "" : "; `--all` lists them") + ").\n";
  }
  text += "Event rows show how many events their group holds.\n";
  const auto table = [&](bool only_beyond) {
    std::string rows = "\n| score | events | baseline | current | change | |\n|---|---:|---:|---:|---:|---|\n";
    for (const ScoreDifference& d : comparison.scores) {
      if (only_beyond && !d.beyond) continue;
      if (!d.compared && !all) continue;
      std::string change = "–";
      if (d.baseline && d.current) {
        change = Format("%+.3f", *d.current - *d.baseline);
        if (d.timing && *d.baseline != 0.0) {
          change += " (" + Format("%+.1f", 100.0 * (*d.current - *d.baseline) / std::abs(*d.baseline)) + " %)";
        }
      }
      const std::string status = !d.compared ? "not compared (timing)" : d.beyond ? "**beyond**" : "ok";
      rows += "| " + d.key + " | " + EventsCell(d) + " | " + Cell(d.baseline) + " | " + Cell(d.current) + " | " +
              change + " | " + status + " |\n";
    }
    return rows;
  };
  if (comparison.beyond > 0) text += "\n### Beyond tolerance\n" + table(true);
  if (all || comparison.beyond == 0) text += "\n### All scores\n" + table(false);
  return text;
}

nlohmann::ordered_json ComparisonToJson(const Comparison& comparison, const CompareOptions& options) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const ScoreDifference& d : comparison.scores) {
    nlohmann::ordered_json row = {{"score", d.key},
                                  {"kind", d.timing ? "timing" : "score"},
                                  {"compared", d.compared},
                                  {"baseline", Optional(d.baseline)},
                                  {"current", Optional(d.current)},
                                  {"beyond", d.beyond}};
    if (d.baseline_events || d.current_events) {
      row["events"] = {{"baseline", d.baseline_events ? nlohmann::ordered_json(*d.baseline_events) : nullptr},
                       {"current", d.current_events ? nlohmann::ordered_json(*d.current_events) : nullptr}};
    }
    rows.push_back(row);
  }
  nlohmann::ordered_json sections = nlohmann::ordered_json::object();
  for (const auto& [section, count] : comparison.compared_by_section) sections[section] = count;
  return {{"tolerance", options.tolerance},
          {"timing", options.timing},
          {"timing_tolerance", options.timing_tolerance},
          {"regressions_only", options.regressions_only},
          {"compared", comparison.compared},
          {"timing_left_out", comparison.timing_left_out},
          {"beyond", comparison.beyond},
          {"compared_by_section", sections},
          {"scores", rows}};
}

}  // namespace rrbench::metrics
