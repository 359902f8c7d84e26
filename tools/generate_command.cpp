#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "dataset/core/shard.h"

#include "dataset/core/atomic_file.h"
#include "dataset/generator/benchmark_generator.h"
#include "tools/command.h"
#include "tools/progress_bar.h"

namespace rrbench::tools {

namespace {

struct Options {
  std::string preset = "mini";
  std::string out;
  std::optional<uint64_t> seed;
  int jobs = 1;
  std::string assets;
  bool no_contact_sheets = false;
  std::string shard;
  bool merge = false;
};

/// Generates (a shard of) the benchmark into options.out, which exists, and reports it.
int Generate(const Options& options, const Preset& preset, GenerateOptions& generate, ProgressBar& bar) {
  const auto start = std::chrono::steady_clock::now();
  if (!options.shard.empty()) {
    const Shard shard = ParseShard(options.shard);
    const std::vector<int> scene_ids = GenerateBenchmarkShard(preset, options.out, generate, shard);
    bar.Finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::string list;
    for (int scene_id : scene_ids) list += " " + std::to_string(scene_id);
    std::cerr << "rrbench: shard " << shard.ToString() << " rendered " << scene_ids.size() << " videos (scenes"
              << (list.empty() ? " none" : list) << ") in " << static_cast<int>(seconds + 0.5) << " s into "
              << options.out << "; after every shard: rrbench generate --merge\n";
    return 0;
  }
  generate.merge = options.merge;
  const BenchmarkInfo info = GenerateBenchmark(preset, options.out, generate);
  bar.Finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int videos = 0, episodes = 0, events = 0;
  for (const FamilyInfo& family : info.families) {
    videos += family.videos;
    episodes += family.episodes;
    events += family.events;
  }
  std::cerr << "rrbench: generated " << videos << " videos, " << episodes << " episodes, " << events
            << " lost-reappear events in " << static_cast<int>(seconds + 0.5) << " s into " << options.out
            << " (rrbench info " << options.out << " prints its Table I)\n";
  return 0;
}

}  // namespace

void AddGenerateCommand(CLI::App& app, Action& run) {
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand("generate", "Generate a benchmark: render every video of a preset into BOP episode folders");
  command->add_option("--preset", options->preset, "mini, dev, full, or a preset file (scenes/*.json)")->capture_default_str();
  command->add_option("--out", options->out, "benchmark folder to create (or to resume)")->required();
  command->add_option("--seed", options->seed, "replaces the preset's seed");
  command->add_option("--jobs", options->jobs, "videos generated at once (each uses cores / jobs render threads)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  command->add_option("--assets", options->assets, "folder of real meshes (NAME.ply/.obj/..., with NAME.asset.json sidecars or an assets.json for units, up axis, yaw, origin, parts, BOP models) that replace procedural assets; it must exist and replace at least one");
  command->add_flag("--no-contact-sheets", options->no_contact_sheets, "skip contact_sheet.png in each scene folder");
  command->add_option("--shard", options->shard,
                      "K/N: render only shard K (0-based) of N, a partition of the videos by render cost; "
                      "then one --merge run annotates and writes benchmark.json (docs/cluster.md)");
  command->add_flag("--merge", options->merge,
                    "join the shards in --out: render nothing, fail naming the videos left unfinished")
      ->excludes("--shard");
  command->footer(
      "Examples:\n"
      "  rrbench generate --preset mini --out out/mini\n"
      "  rrbench generate --preset full --out out/full --jobs 2\n"
      "  rrbench generate --preset scenes/my_preset.json --out out/mine --assets ~/ycb_models\n"
      "  rrbench generate --preset mini --out out/mini --shard 0/3   # ... 1/3, 2/3, at once or anywhere\n"
      "  rrbench generate --preset mini --out out/mini --merge\n"
      "An interrupted run (or shard) is resumed by the same command; the result is byte-identical\n"
      "to one uninterrupted, unsharded run.");
  command->callback([&run, options] {
    run = [options] {
      const Preset preset = ReadPreset(ResolvePresetPath(options->preset));
      GenerateOptions generate;
      generate.seed = options->seed;
      generate.jobs = options->jobs;
      generate.assets_dir = options->assets;
      generate.contact_sheets = !options->no_contact_sheets;
      ProgressBar bar("generate");
      generate.progress = [&bar](const GenerateProgress& progress) {
        bar.Update(progress.frames_done, progress.frames_total,
                   std::to_string(progress.videos_done) + "/" + std::to_string(progress.videos_total) + " videos");
      };
      const bool existed = std::filesystem::exists(options->out);
      EnsureWritableFolder(options->out);
      try {
        return Generate(*options, preset, generate, bar);
      } catch (...) {
        // A run refused before it wrote anything (a bad --assets folder, a bad shard) leaves
        // no empty folder behind.
        std::error_code error;
        if (!existed && std::filesystem::is_empty(options->out, error)) std::filesystem::remove(options->out, error);
        throw;
      }
    };
  });
}

}  // namespace rrbench::tools
