#pragma once

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "metrics/rescoring.h"
#include "metrics/tables.h"

namespace rrbench::metrics {

/// What `rrbench report` does, as options.
struct ReportOptions {
  std::vector<std::filesystem::path> scores_files;  ///< one scores.json per method, table order
  std::filesystem::path out_dir;
  std::set<std::string> formats = {"md", "tex", "csv", "json"};  ///< table formats written
  /// Score options for every method; empty: the first file's recorded options. Every method is
  /// rescored with the same options from its cached frame errors (no error is recomputed).
  std::optional<ScoreOptions> scores;
  bool plots = true;
  bool all_timelines = false;  ///< timelines of every episode, not only those with events
  void Check() const;          ///< throws InputError for no files, no out_dir, unknown format
};

struct ReportOutput {
  std::vector<MethodScores> methods;
  Table accuracy, summary, recovery, state_honesty;
  std::vector<std::pair<std::string, Table>> runtime;  ///< (method, table) for methods with module timings
  std::vector<std::pair<std::string, Table>> funnel;   ///< (method, table) for methods that logged recovery work
  std::vector<std::filesystem::path> written;
};

/// Rescores each method, builds Table II (accuracy.*), Table III (summary.*), Table IV
/// (recovery.*), the state-honesty table (state_honesty.*), runtime_<FileNameOf(method)>.* and,
/// for methods that logged recovery work, funnel_<FileNameOf(method)>.* (the funnel as eval
/// recorded it) in each format, and the plots (plots/), atomically.
ReportOutput WriteReport(const ReportOptions& options);

}  // namespace rrbench::metrics
