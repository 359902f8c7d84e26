#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metrics/aggregation.h"
#include "metrics/recovery_funnel.h"
#include "metrics/runtime.h"

namespace rrbench::metrics {

/// One cell; `span` > 1 only in header rows (columns it covers).
struct TableCell {
  std::string text;
  bool bold = false;
  int span = 1;
};

/// A table independent of its output format: header rows (with column spans), body rows of
/// plain cells, and the body rows that a rule (\midrule) precedes.
struct Table {
  std::string caption;
  std::string label;  ///< LaTeX label, e.g. "tab:main_results"
  std::vector<std::vector<TableCell>> header;
  std::vector<std::vector<TableCell>> rows;
  std::vector<size_t> rules_before;  ///< body row indices
  int label_columns = 1;             ///< leading columns of text (left-aligned)

  /// One name per column: the header rows joined top to bottom ("RRTrack ADD-S AR").
  std::vector<std::string> ColumnNames() const;
};

/// The paper's Table II: objects grouped by family (rows) against methods x (ADD AUC, ADD AR,
/// ADD-S AUC, ADD-S AR), with a MEAN row (equal-weight families) and an FPS row; the best value
/// of each row and metric in bold. Objects without evaluated frames in every method are left out.
Table AccuracyTable(const std::vector<MethodScores>& methods);

/// The paper's Table III layout: one row per method (or setting) with MEAN ADD AUC/AR,
/// ADD-S AUC/AR and FPS; the best of each column in bold.
Table SummaryTable(const std::vector<MethodScores>& methods);

/// The paper's Table IV layout: one row per method with Success, ADD, ADD-S (post-recovery,
/// printed as fractions as the paper does), median Delay (frames, lowest in bold) and FPS.
Table RecoveryTable(const std::vector<MethodScores>& methods);

/// State honesty (docs/metrics.md): per method, one row per family and a MEAN row (equal-weight
/// rates, summed counts) with the six cells (frames), the silent-failure, ghost and false-loss
/// rates (%), the bad stretches detected / all and the median loss-detection delay (frames).
Table StateHonestyTable(const std::vector<MethodScores>& methods);

/// The recovery funnel of one method (docs/metrics.md): per family and in all, the events whose
/// reappearance window reached each stage of the logged recovery work.
Table RecoveryFunnelTable(const std::string& method, const RecoveryFunnel& funnel,
                          const std::vector<std::string>& families);

/// Mean per-frame cost of each module for one method, one column per state group.
Table RuntimeTable(const std::string& method, const std::map<std::string, RuntimeGroup>& runtime);

/// Renderers. Markdown and CSV flatten the header rows into ColumnNames; JSON is an array of
/// objects keyed by ColumnNames (numbers where a cell parses as one, null for "–").
std::string ToMarkdown(const Table& table);
std::string ToLatex(const Table& table);  ///< booktabs: \toprule, \midrule, \bottomrule, \textbf
std::string ToCsv(const Table& table);
nlohmann::ordered_json ToJson(const Table& table);

}  // namespace rrbench::metrics
