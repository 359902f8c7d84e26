#include "metrics/tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

namespace rrbench::metrics {

namespace {

const char* const kNone = "–";

std::string Format(double value, int decimals) {
  if (!std::isfinite(value)) return kNone;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

// Bold the best of `values` (by their printed value, so ties in the table are ties here).
void BoldBest(std::vector<TableCell*> cells, bool higher_is_better) {
  std::vector<double> values;
  for (TableCell* cell : cells) values.push_back(cell->text == kNone ? NAN : std::stod(cell->text));
  double best = NAN;
  for (double value : values) {
    if (std::isnan(value)) continue;
    if (std::isnan(best) || (higher_is_better ? value > best : value < best)) best = value;
  }
  if (std::isnan(best) || cells.size() < 2) return;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (values[i] == best) cells[i]->bold = true;
  }
}

std::string EscapeLatex(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    if (c == '_' || c == '&' || c == '%' || c == '#') escaped += '\\';
    escaped += c;
  }
  return escaped == kNone ? "--" : escaped;
}

std::string EscapeCsv(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// One string per column. A header cell names every column it spans; a body cell that spans
// columns (the FPS row) fills the first and leaves the others empty.
std::vector<std::string> Expand(const std::vector<TableCell>& row, bool header) {
  std::vector<std::string> columns;
  for (const TableCell& cell : row) {
    for (int i = 0; i < cell.span; ++i) columns.push_back(header || i == 0 ? cell.text : "");
  }
  return columns;
}

}  // namespace

std::vector<std::string> Table::ColumnNames() const {
  std::vector<std::string> names;
  for (const auto& row : header) {
    const std::vector<std::string> columns = Expand(row, true);
    names.resize(std::max(names.size(), columns.size()));
    for (size_t i = 0; i < columns.size(); ++i) {
      if (columns[i].empty()) continue;
      names[i] += (names[i].empty() ? "" : " ") + columns[i];
    }
  }
  return names;
}

Table AccuracyTable(const std::vector<MethodScores>& methods) {
  Table table;
  table.caption = "Comparison per object: ADD and ADD-S AUC up to 0.1d and AR at 0.1d (%)";
  table.label = "tab:main_results";
  table.label_columns = 2;
  std::vector<TableCell> top = {{"Scenario"}, {"Object"}}, middle = {{""}, {""}}, bottom = {{""}, {""}};
  for (const MethodScores& method : methods) {
    top.push_back({method.method, false, 4});
    middle.push_back({"ADD", false, 2});
    middle.push_back({"ADD-S", false, 2});
    for (const char* name : {"AUC", "AR", "AUC", "AR"}) bottom.push_back({name});
  }
  table.header = {top, middle, bottom};
  if (methods.empty()) return table;

  const auto metrics_of = [](const AccuracyScores& s) {
    return std::vector<double>{s.add_auc, s.add_ar, s.adds_auc, s.adds_ar};
  };
  const auto add_row = [&](const std::string& first, const std::string& second,
                           const std::function<const AccuracyScores*(const MethodScores&)>& pick) {
    std::vector<TableCell> row = {{first}, {second}};
    for (const MethodScores& method : methods) {
      const AccuracyScores* scores = pick(method);
      for (double value : scores ? metrics_of(*scores) : std::vector<double>(4, NAN)) row.push_back({Format(value, 1)});
    }
    for (size_t metric = 0; metric < 4; ++metric) {
      std::vector<TableCell*> cells;
      for (size_t m = 0; m < methods.size(); ++m) cells.push_back(&row[2 + 4 * m + metric]);
      BoldBest(cells, true);
    }
    table.rows.push_back(row);
  };
  const MethodScores& first = methods.front();
  for (const std::string& family : first.families) {
    std::set<int> objects;
    for (const MethodScores& method : methods) {
      for (const auto& [obj_id, scores] : method.objects) {
        if (method.object_families.count(obj_id) && method.object_families.at(obj_id) == family) objects.insert(obj_id);
      }
    }
    if (objects.empty()) continue;
    table.rules_before.push_back(table.rows.size());
    bool first_row = true;
    for (int obj_id : objects) {
      const std::string name = first.object_names.count(obj_id) ? first.object_names.at(obj_id) : std::to_string(obj_id);
      add_row(first_row ? family : "", name, [obj_id](const MethodScores& m) {
        const auto found = m.objects.find(obj_id);
        return found == m.objects.end() ? nullptr : &found->second;
      });
      first_row = false;
    }
  }
  table.rules_before.push_back(table.rows.size());
  add_row("MEAN", "", [](const MethodScores& m) { return &m.mean; });
  std::vector<TableCell> fps = {{"FPS (Hz)"}, {""}};
  std::vector<TableCell*> fps_cells;
  for (const MethodScores& method : methods) fps.push_back({Format(method.mean_fps, 1), false, 4});
  for (size_t m = 0; m < methods.size(); ++m) fps_cells.push_back(&fps[2 + m]);
  BoldBest(fps_cells, true);
  table.rows.push_back(fps);
  return table;
}

Table SummaryTable(const std::vector<MethodScores>& methods) {
  Table table;
  table.caption = "Equal-family MEAN: ADD and ADD-S AUC up to 0.1d and AR at 0.1d (%), FPS";
  table.label = "tab:summary";
  table.header = {{{"Method"}, {"ADD", false, 2}, {"ADD-S", false, 2}, {"FPS"}},
                  {{""}, {"AUC"}, {"AR"}, {"AUC"}, {"AR"}, {""}}};
  for (const MethodScores& m : methods) {
    table.rows.push_back({{m.method}, {Format(m.mean.add_auc, 1)}, {Format(m.mean.add_ar, 1)},
                          {Format(m.mean.adds_auc, 1)}, {Format(m.mean.adds_ar, 1)}, {Format(m.mean_fps, 1)}});
  }
  for (size_t column = 1; column <= 5; ++column) {
    std::vector<TableCell*> cells;
    for (auto& row : table.rows) cells.push_back(&row[column]);
    BoldBest(cells, true);
  }
  return table;
}

Table RecoveryTable(const std::vector<MethodScores>& methods) {
  Table table;
  table.caption = "Event-level recovery: success rate, post-recovery ADD and ADD-S point-level AR "
                  "(fractions), median delay (frames), FPS";
  table.label = "tab:recovery";
  table.header = {{{"Setting"}, {"Success"}, {"ADD"}, {"ADD-S"}, {"Delay"}, {"FPS"}}};
  for (const MethodScores& m : methods) {
    table.rows.push_back({{m.method}, {Format(m.events.success_rate / 100.0, 3)}, {Format(m.events.post_add / 100.0, 3)},
                          {Format(m.events.post_adds / 100.0, 3)}, {Format(m.events.median_delay, 1)},
                          {Format(m.mean_fps, 1)}});
  }
  for (size_t column = 1; column <= 5; ++column) {
    std::vector<TableCell*> cells;
    for (auto& row : table.rows) cells.push_back(&row[column]);
    BoldBest(cells, column != 4);  // a shorter delay is better
  }
  return table;
}

Table StateHonestyTable(const std::vector<MethodScores>& methods) {
  Table table;
  table.caption = "State honesty: frames per cell (ground truth correct / wrong / absent x tracker "
                  "confident / lost), silent-failure, ghost and false-loss rates (%), bad stretches "
                  "detected, median loss-detection delay (frames)";
  table.label = "tab:state_honesty";
  table.label_columns = 2;
  table.header = {{{"Method"}, {"Family"}, {"Correct", false, 2}, {"Wrong", false, 2}, {"Absent", false, 2},
                   {"Silent"}, {"Ghost"}, {"False loss"}, {"Detected"}, {"Delay"}},
                  {{""}, {""}, {"conf."}, {"lost"}, {"conf."}, {"lost"}, {"conf."}, {"lost"},
                   {"%"}, {"%"}, {"%"}, {"stretches"}, {"frames"}}};
  const auto add_row = [&](const std::string& method, const std::string& family, const StateHonesty& h) {
    table.rows.push_back({{method}, {family}, {std::to_string(h.correct_confident)}, {std::to_string(h.correct_lost)},
                          {std::to_string(h.wrong_confident)}, {std::to_string(h.wrong_lost)},
                          {std::to_string(h.absent_confident)}, {std::to_string(h.absent_lost)},
                          {Format(h.silent_failure_rate, 1)}, {Format(h.ghost_rate, 1)},
                          {Format(h.false_loss_rate, 1)},
                          {std::to_string(h.detected_stretches) + "/" + std::to_string(h.stretches)},
                          {Format(h.median_detection_delay, 1)}});
  };
  for (const MethodScores& m : methods) {
    table.rules_before.push_back(table.rows.size());
    bool first = true;
    for (const std::string& family : m.families) {
      const auto found = m.family_honesty.find(family);
      if (found == m.family_honesty.end()) continue;
      add_row(first ? m.method : "", family, found->second);
      first = false;
    }
    add_row(first ? m.method : "", "MEAN", m.mean_honesty);
  }
  return table;
}

Table RecoveryFunnelTable(const std::string& method, const RecoveryFunnel& funnel,
                          const std::vector<std::string>& families) {
  Table table;
  table.caption = "Recovery funnel, " + method + ": events whose reappearance window has recovery work, a "
                  "candidate region on the target (IoU >= 0.5), a hypothesis within 0.1d before and after "
                  "refinement, a correct accepted one";
  table.label = "tab:recovery_funnel";
  table.header = {{{"Family"}, {"Events"}, {"Work"}, {"Region"}, {"Before"}, {"After"}, {"Accepted"}}};
  const auto add_row = [&](const std::string& name, const FunnelCounts& c) {
    table.rows.push_back({{name}, {std::to_string(c.events)}, {std::to_string(c.with_work)},
                          {std::to_string(c.region)}, {std::to_string(c.before)}, {std::to_string(c.after)},
                          {std::to_string(c.accepted)}});
  };
  for (const std::string& family : families) {
    const auto found = funnel.families.find(family);
    if (found != funnel.families.end() && found->second.events > 0) add_row(family, found->second);
  }
  table.rules_before.push_back(table.rows.size());
  add_row("all", funnel.all);
  return table;
}

Table RuntimeTable(const std::string& method, const std::map<std::string, RuntimeGroup>& runtime) {
  Table table;
  table.caption = "Mean runtime per frame of each module (ms), " + method;
  table.label = "tab:runtime";
  std::vector<std::string> groups;
  if (runtime.count("all")) groups.push_back("all");
  for (const auto& [name, group] : runtime) {
    if (name != "all") groups.push_back(name);
  }
  std::vector<TableCell> header = {{"Module"}};
  for (const std::string& group : groups) {
    header.push_back({group + " (" + std::to_string(runtime.at(group).frames) + " frames)"});
  }
  table.header = {header};
  std::set<std::string> modules;
  for (const auto& [name, group] : runtime) {
    for (const auto& [module, ms] : group.mean_module_ms) modules.insert(module);
  }
  for (const std::string& module : modules) {
    std::vector<TableCell> row = {{module}};
    for (const std::string& group : groups) {
      const auto& per_module = runtime.at(group).mean_module_ms;
      const auto found = per_module.find(module);
      row.push_back({Format(found == per_module.end() ? 0.0 : found->second, 2)});
    }
    table.rows.push_back(row);
  }
  table.rules_before.push_back(table.rows.size());
  std::vector<TableCell> total = {{"frame total"}};
  for (const std::string& group : groups) total.push_back({Format(runtime.at(group).mean_total_ms, 2)});
  table.rows.push_back(total);
  return table;
}

std::string ToMarkdown(const Table& table) {
  const std::vector<std::string> names = table.ColumnNames();
  std::string text = "**" + table.caption + "**\n\n|";
  for (const std::string& name : names) text += " " + name + " |";
  text += "\n|";
  for (size_t i = 0; i < names.size(); ++i) text += static_cast<int>(i) < table.label_columns ? "---|" : "---:|";
  text += "\n";
  for (const auto& row : table.rows) {
    text += "|";
    for (const TableCell& cell : row) {
      const std::string content = cell.bold ? "**" + cell.text + "**" : cell.text;
      text += " " + content + " |";
      for (int i = 1; i < cell.span; ++i) text += "  |";
    }
    text += "\n";
  }
  return text;
}

std::string ToLatex(const Table& table) {
  const size_t columns = table.ColumnNames().size();
  std::string spec(table.label_columns, 'l');
  spec += std::string(columns - table.label_columns, 'c');
  std::string text = "\\begin{table}[!htbp]\n\\centering\n\\caption{" + EscapeLatex(table.caption) + "}\n\\label{" +
                     table.label + "}\n\\begin{tabular}{" + spec + "}\n\\toprule\n";
  for (const auto& row : table.header) {
    std::vector<std::string> cells;
    size_t column = 0;
    std::string rules;
    for (const TableCell& cell : row) {
      const std::string content = EscapeLatex(cell.text);
      if (cell.span > 1) {
        cells.push_back("\\multicolumn{" + std::to_string(cell.span) + "}{c}{" + content + "}");
        rules += "\\cmidrule(lr){" + std::to_string(column + 1) + "-" + std::to_string(column + cell.span) + "}";
      } else {
        cells.push_back(content);
      }
      column += cell.span;
    }
    std::string line;
    for (size_t i = 0; i < cells.size(); ++i) line += (i ? " & " : "") + cells[i];
    text += line + " \\\\\n" + (rules.empty() ? "" : rules + "\n");
  }
  text += "\\midrule\n";  // between header and body
  for (size_t r = 0; r < table.rows.size(); ++r) {
    if (r > 0 && std::find(table.rules_before.begin(), table.rules_before.end(), r) != table.rules_before.end()) {
      text += "\\midrule\n";
    }
    std::string line;
    for (size_t i = 0; i < table.rows[r].size(); ++i) {
      const TableCell& cell = table.rows[r][i];
      std::string content = EscapeLatex(cell.text);
      if (cell.bold) content = "\\textbf{" + content + "}";
      if (cell.span > 1) content = "\\multicolumn{" + std::to_string(cell.span) + "}{c}{" + content + "}";
      line += (i ? " & " : "") + content;
    }
    text += line + " \\\\\n";
  }
  text += "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return text;
}

std::string ToCsv(const Table& table) {
  std::string text;
  const std::vector<std::string> names = table.ColumnNames();
  for (size_t i = 0; i < names.size(); ++i) text += (i ? "," : "") + EscapeCsv(names[i]);
  text += "\n";
  for (const auto& row : table.rows) {
    const std::vector<std::string> cells = Expand(row, false);
    for (size_t i = 0; i < cells.size(); ++i) text += (i ? "," : "") + EscapeCsv(cells[i] == kNone ? "" : cells[i]);
    text += "\n";
  }
  return text;
}

nlohmann::ordered_json ToJson(const Table& table) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const std::vector<std::string> names = table.ColumnNames();
  for (const auto& row : table.rows) {
    const std::vector<std::string> cells = Expand(row, false);
    nlohmann::ordered_json entry = nlohmann::ordered_json::object();
    for (size_t i = 0; i < cells.size() && i < names.size(); ++i) {
      const std::string& cell = cells[i];
      if (cell.empty() && static_cast<int>(i) >= table.label_columns) continue;  // covered by a span
      if (cell == kNone) {
        entry[names[i]] = nullptr;
        continue;
      }
      char* end = nullptr;
      const double value = std::strtod(cell.c_str(), &end);
      if (!cell.empty() && end == cell.c_str() + cell.size() && static_cast<int>(i) >= table.label_columns) {
        entry[names[i]] = value;
      } else {
        entry[names[i]] = cell;
      }
    }
    rows.push_back(entry);
  }
  return {{"caption", table.caption}, {"columns", names}, {"rows", rows}};
}

}  // namespace rrbench::metrics
