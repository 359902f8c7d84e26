#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "dataset/engine/generator.h"

namespace rrbench {

/// Options of the render benchmark (`rrbench bench render`).
struct RenderBenchmarkOptions {
  int frames = 60;        ///< frames per repetition
  int repeats = 3;        ///< repetitions; the figures are medians over them
  int threads = 0;        ///< renderer threads, 0 = all hardware threads
  bool rays_only = false; ///< measure only the primary-ray limit, not full frames
  std::string sensor = "perfect";  ///< perfect | tof | stereo
  /// Where the frames are written; empty = a fresh folder under the system temporary folder,
  /// removed afterwards.
  std::filesystem::path output_dir;

  /// Throws InputError for frames, repeats < 1, threads < 0 or an unknown sensor.
  void Check() const;
};

/// Medians over the repetitions; a figure not measured is 0.
struct RenderBenchmarkResult {
  double frames_per_s = 0.0;           ///< full frames rendered and written to disk per second
  double mrays_per_s = 0.0;            ///< all rays of those frames (primary, shadow, masks)
  double rays_only_mrays_per_s = 0.0;  ///< primary rays only, no shading, nothing written
  int width = 0, height = 0, objects = 0, frames = 0, repeats = 0, threads = 0;
  std::vector<double> frames_per_s_runs;
  std::vector<double> rays_only_mrays_per_s_runs;
};

/// The fixed benchmark scene: 640 x 480, three textured moving objects (box, sphere,
/// cylinder) over a floor, one directional light with shadows, `frames` frames at 30 Hz.
SceneDescription MakeRenderBenchmarkScene(int frames);

/// Runs the benchmark: GenerateScene of the fixed scene into a fresh folder per repetition
/// (so nothing is resumed), then the primary-ray limit on the same poses.
RenderBenchmarkResult RunRenderBenchmark(const RenderBenchmarkOptions& options);

}  // namespace rrbench
