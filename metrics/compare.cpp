#include "metrics/compare.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "dataset/core/input_error.h"

namespace rrbench::metrics {

namespace {

bool Skipped(const std::string& key) {
  static const std::set<std::string> kSkipped = {"options", "diagnostics", "runtime", "units", "outcomes",
                                                 "signature", "frame_errors", "scoring_context", "method",
                                                 "name", "family"};
  return kSkipped.count(key) > 0;
}

// Every number (or null) under `value`, by dotted path, in document order.
void Flatten(const nlohmann::json& value, const std::string& path, std::vector<std::string>& order,
             std::map<std::string, std::optional<double>>& out) {
  if (value.is_object()) {
    for (const auto& item : value.items()) {
      if (Skipped(item.key())) continue;
      Flatten(item.value(), path.empty() ? item.key() : path + "." + item.key(), order, out);
    }
  } else if (value.is_number() || value.is_null()) {
    if (!out.count(path)) order.push_back(path);
    out[path] = value.is_number() ? std::optional<double>(value.get<double>()) : std::nullopt;
  }
}

bool LowerIsBetter(const std::string& key) {
  const auto ends_with = [&key](const std::string& suffix) {
    return key.size() >= suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends_with("median_delay") || ends_with("missing");
}

std::string Cell(const std::optional<double>& value) {
  if (!value) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", *value);
  return buffer;
}

}  // namespace

void CompareOptions::Check() const {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) throw InputError("", "--tolerance", "a finite number >= 0");
}

Comparison CompareScores(const nlohmann::json& baseline, const nlohmann::json& current, const CompareOptions& options) {
  options.Check();
  std::vector<std::string> order, current_order;
  std::map<std::string, std::optional<double>> base_values, current_values;
  Flatten(baseline, "", order, base_values);
  Flatten(current, "", current_order, current_values);
  for (const std::string& key : current_order) {
    if (!base_values.count(key)) order.push_back(key);
  }
  Comparison comparison;
  for (const std::string& key : order) {
    ScoreDifference difference;
    difference.key = key;
    const bool in_base = base_values.count(key), in_current = current_values.count(key);
    if (in_base) difference.baseline = base_values.at(key);
    if (in_current) difference.current = current_values.at(key);
    if (!in_base || !in_current || difference.baseline.has_value() != difference.current.has_value()) {
      difference.beyond = true;
    } else if (difference.baseline) {
      const double delta = *difference.current - *difference.baseline;
      const double worse = LowerIsBetter(key) ? delta : -delta;
      difference.beyond = options.regressions_only ? worse > options.tolerance : std::abs(delta) > options.tolerance;
    }
    comparison.beyond += difference.beyond;
    comparison.scores.push_back(difference);
  }
  return comparison;
}

std::string ComparisonToMarkdown(const Comparison& comparison, const CompareOptions& options, bool all) {
  char tolerance[32];
  std::snprintf(tolerance, sizeof(tolerance), "%g", options.tolerance);
  std::string text = "## Score comparison\n\n" + std::to_string(comparison.scores.size()) + " scores compared, " +
                     std::to_string(comparison.beyond) + " beyond tolerance " + tolerance +
                     (options.regressions_only ? " (regressions only)" : "") + ".\n";
  const auto table = [&](bool only_beyond) {
    std::string rows = "\n| score | baseline | current | change | |\n|---|---:|---:|---:|---|\n";
    for (const ScoreDifference& d : comparison.scores) {
      if (only_beyond && !d.beyond) continue;
      std::string change = "–";
      if (d.baseline && d.current) {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), "%+.3f", *d.current - *d.baseline);
        change = buffer;
      }
      rows += "| " + d.key + " | " + Cell(d.baseline) + " | " + Cell(d.current) + " | " + change + " | " +
              (d.beyond ? "**beyond**" : "ok") + " |\n";
    }
    return rows;
  };
  if (comparison.beyond > 0) text += "\n### Beyond tolerance\n" + table(true);
  if (all || comparison.beyond == 0) text += "\n### All scores\n" + table(false);
  return text;
}

}  // namespace rrbench::metrics
