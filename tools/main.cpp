// rrbench: the command line of the rrbench toolkit. Thin: each subcommand parses its options,
// calls one library function and turns errors into one line on stderr.
#include <exception>
#include <iostream>

#include "dataset/core/input_error.h"
#include "tools/command.h"
#include "tools/tracker_plugins.h"

int main(int argc, char** argv) {
  // Plugins first: the --tracker help of track, run and bench lists their trackers.
  try {
    rrbench::tools::LoadTrackerPlugins();
  } catch (const rrbench::InputError& e) {
    std::cerr << "rrbench: " << e.what() << '\n';
    return 2;
  }
  CLI::App app{
      "rrbench: an offline benchmark and evaluation toolkit for 6D pose tracking through fast "
      "motion, occlusion and reappearance.\n"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("rrbench ") + RRBENCH_VERSION);
  app.footer(
      "Run 'rrbench COMMAND --help' for the options of a command.\n"
      "RRBENCH_PLUGINS=lib1.so:lib2.so loads tracker plugins (docs/custom_tracker.md).");

  rrbench::tools::Action run;
  rrbench::tools::AddGenerateCommand(app, run);
  rrbench::tools::AddInfoCommand(app, run);
  rrbench::tools::AddTrackCommand(app, run);
  rrbench::tools::AddEvalCommand(app, run);
  rrbench::tools::AddOverlayCommand(app, run);
  rrbench::tools::AddReportCommand(app, run);
  rrbench::tools::AddCompareCommand(app, run);
  rrbench::tools::AddRunCommand(app, run);
  rrbench::tools::AddDiagnoseCommand(app, run);
  rrbench::tools::AddFitCommand(app, run);
  CLI::App* bench = app.add_subcommand("bench", "Measure the speed of rrbench's parts on fixed workloads");
  bench->require_subcommand(1);
  rrbench::tools::AddBenchRenderSubcommand(*bench, run);
  rrbench::tools::AddBenchMetricsSubcommand(*bench, run);
  rrbench::tools::AddBenchRefineSubcommand(*bench, run);
  rrbench::tools::AddBenchTrackSubcommand(*bench, run);
  rrbench::tools::AddBenchSegmenterSubcommand(*bench, run);
  rrbench::tools::AddBenchTemplatesSubcommand(*bench, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "rrbench: " << e.what() << " (see 'rrbench --help')\n";
    return 2;
  }
  try {
    return run();
  } catch (const rrbench::InputError& e) {
    std::cerr << "rrbench: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rrbench: internal error: " << e.what() << '\n';
    return 1;
  }
}
