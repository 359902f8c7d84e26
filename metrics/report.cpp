#include "metrics/report.h"

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "metrics/plots.h"
#include "metrics/scores_json.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

void ReportOptions::Check() const {
  if (scores_files.empty()) throw InputError("", "SCORES", "at least one scores.json");
  if (out_dir.empty()) throw InputError("", "--out", "an output folder");
  for (const std::string& format : formats) {
    if (format != "md" && format != "tex" && format != "csv" && format != "json") {
      throw InputError("", "--format", "md, tex, csv or json (got '" + format + "')");
    }
  }
  if (scores) scores->Check();
}

ReportOutput WriteReport(const ReportOptions& options) {
  options.Check();
  ScoreOptions score_options;
  if (options.scores) {
    score_options = *options.scores;
  } else {
    const fs::path& first = options.scores_files.front();
    score_options = ScoreOptionsFromJson(ReadJsonFile(first)["options"], first.string());
  }
  ReportOutput output;
  std::vector<std::vector<FrameErrorRecord>> records;
  std::vector<GtEvent> events;
  std::vector<std::string> families;
  size_t objects = 0;
  for (const fs::path& file : options.scores_files) {
    LoadedEvaluation loaded = LoadEvaluation(file, &score_options);
    output.methods.push_back(loaded.scores);
    records.push_back(std::move(loaded.records));
    if (file == options.scores_files.front()) {
      events = loaded.context.events;
      families = loaded.context.families;
      objects = loaded.context.objects.size();
    } else if (loaded.context.families != families || loaded.context.events.size() != events.size() ||
               loaded.context.objects.size() != objects) {
      throw InputError(file.string(), "scoring_context",
                       "the same benchmark as " + options.scores_files.front().string() +
                           " (families, objects and events differ)");
    }
    if (!loaded.runtime.empty()) {
      output.runtime.emplace_back(loaded.scores.method, RuntimeTable(loaded.scores.method, loaded.runtime));
    }
    if (loaded.funnel && loaded.funnel->all.with_work > 0) {
      output.funnel.emplace_back(loaded.scores.method,
                                 RecoveryFunnelTable(loaded.scores.method, *loaded.funnel, families));
    }
  }
  output.accuracy = AccuracyTable(output.methods);
  output.summary = SummaryTable(output.methods);
  output.recovery = RecoveryTable(output.methods);
  output.state_honesty = StateHonestyTable(output.methods);
  const auto write_table = [&](const Table& table, const std::string& name) {
    for (const std::string& format : options.formats) {
      const fs::path path = options.out_dir / (name + "." + format);
      if (format == "md") WriteFileAtomically(path, ToMarkdown(table));
      if (format == "tex") WriteFileAtomically(path, ToLatex(table));
      if (format == "csv") WriteFileAtomically(path, ToCsv(table));
      if (format == "json") WriteJsonFile(nlohmann::json(ToJson(table)), path);
      output.written.push_back(path);
    }
  };
  write_table(output.accuracy, "accuracy");
  write_table(output.summary, "summary");
  write_table(output.recovery, "recovery");
  write_table(output.state_honesty, "state_honesty");
  for (const auto& [method, table] : output.runtime) write_table(table, "runtime_" + FileNameOf(method));
  for (const auto& [method, table] : output.funnel) write_table(table, "funnel_" + FileNameOf(method));
  if (options.plots) {
    const std::vector<fs::path> plots =
        WritePlots(output.methods, records, events, options.out_dir / "plots", options.all_timelines);
    output.written.insert(output.written.end(), plots.begin(), plots.end());
  }
  return output;
}

}  // namespace rrbench::metrics
