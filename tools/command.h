#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace rrbench::tools {

/// Each subcommand registers itself on the app and sets `run` to the action it performs once
/// the command line is parsed. Actions throw InputError for bad input (exit code 2).
using Action = std::function<int()>;

void AddGenerateCommand(CLI::App& app, Action& run);
void AddInfoCommand(CLI::App& app, Action& run);
void AddTrackCommand(CLI::App& app, Action& run);
void AddRunCommand(CLI::App& app, Action& run);
void AddEvalCommand(CLI::App& app, Action& run);
void AddOverlayCommand(CLI::App& app, Action& run);
void AddReportCommand(CLI::App& app, Action& run);
void AddCompareCommand(CLI::App& app, Action& run);
/// Registers `diagnose` and its subcommands (`refiner`).
void AddDiagnoseCommand(CLI::App& app, Action& run);
/// Registers `fit` with its subcommand `ranker`.
void AddFitCommand(CLI::App& app, Action& run);
/// Registers `metrics` under the `bench` parent command.
void AddBenchMetricsSubcommand(CLI::App& bench, Action& run);
/// Registers `render` under the `bench` parent command.
void AddBenchRenderSubcommand(CLI::App& bench, Action& run);
/// Registers `refine` under the `bench` parent command.
void AddBenchRefineSubcommand(CLI::App& bench, Action& run);
/// Registers `track` under the `bench` parent command.
void AddBenchTrackSubcommand(CLI::App& bench, Action& run);
/// Registers `segmenter` under the `bench` parent command.
void AddBenchSegmenterSubcommand(CLI::App& bench, Action& run);
/// Registers `templates` under the `bench` parent command.
void AddBenchTemplatesSubcommand(CLI::App& bench, Action& run);

}  // namespace rrbench::tools
