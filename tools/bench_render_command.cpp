#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "dataset/engine/render_benchmark.h"
#include "tools/command.h"

namespace rrbench::tools {

void AddBenchRenderSubcommand(CLI::App& bench, Action& run) {
  auto* render = bench.add_subcommand(
      "render", "Frames/s and Mrays/s of the renderer on a fixed 640x480 scene with three "
                "objects and shadows, RGB + depth + all masks written to disk");
  auto options = std::make_shared<RenderBenchmarkOptions>();
  auto json = std::make_shared<bool>(false);
  auto output = std::make_shared<std::string>();
  render->add_option("--frames", options->frames, "frames per repetition")->capture_default_str();
  render->add_option("--repeats", options->repeats, "repetitions; medians are reported")->capture_default_str();
  render->add_option("--threads", options->threads, "renderer threads, 0 = all")->capture_default_str();
  render->add_option("--sensor", options->sensor, "perfect, tof or stereo")->capture_default_str();
  render->add_option("--output", *output, "keep the frames in this folder (default: a temporary one)");
  render->add_flag("--rays-only", options->rays_only, "only the primary-ray limit (no shading, nothing written)");
  render->add_flag("--json", *json, "print {\"frames_per_s\", \"mrays_per_s\", \"rays_only_mrays_per_s\"}");
  render->callback([&run, options, json, output] {
    run = [options, json, output] {
      options->output_dir = *output;
      const RenderBenchmarkResult result = RunRenderBenchmark(*options);
      if (*json) {
        nlohmann::json out = {{"frames_per_s", result.frames_per_s},
                              {"mrays_per_s", result.mrays_per_s},
                              {"rays_only_mrays_per_s", result.rays_only_mrays_per_s}};
        if (options->rays_only) {
          out["frames_per_s"] = nullptr;
          out["mrays_per_s"] = nullptr;
        }
        std::cout << out.dump() << '\n';
        return 0;
      }
      std::cout << std::fixed << std::setprecision(1) << "rrbench bench render: " << result.width << "x"
                << result.height << ", " << result.objects << " objects + floor, shadows, sensor "
                << options->sensor << ", " << result.frames << " frames x " << result.repeats
                << " repeats, " << result.threads << " threads (medians)\n";
      if (!options->rays_only) {
        std::cout << "  full frames written to disk: " << result.frames_per_s << " frames/s, "
                  << result.mrays_per_s << " Mrays/s\n";
      }
      std::cout << "  primary rays only:           " << result.rays_only_mrays_per_s << " Mrays/s\n";
      return 0;
    };
  });
}

}  // namespace rrbench::tools
