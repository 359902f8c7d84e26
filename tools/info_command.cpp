#include <iostream>
#include <memory>

#include "dataset/bop/folder_summary.h"
#include "tools/command.h"

namespace rrbench::tools {

void AddInfoCommand(CLI::App& app, Action& run) {
  struct Options {
    std::string path;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand(
      "info", "Print what a scene folder, a benchmark, a BOP dataset or a results folder holds");
  command->add_option("PATH", options->path, "scene folder, benchmark folder, BOP dataset or split, results folder or file")
      ->required();
  command->add_flag("--json", options->json, "print JSON instead of Markdown");
  command->footer(
      "Examples:\n"
      "  rrbench info out/mini                 # a benchmark: its Table I\n"
      "  rrbench info out/mini/drone/000001    # one scene folder\n"
      "  rrbench info out/results --json       # results files, for machines");
  command->callback([&run, options] {
    run = [options] {
      const nlohmann::ordered_json summary = SummarizeFolder(options->path);
      std::cout << (options->json ? summary.dump(2) + "\n" : SummaryToMarkdown(summary));
      return 0;
    };
  });
}

}  // namespace rrbench::tools
