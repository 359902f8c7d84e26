#include "tools/benchmark_source.h"

#include <iostream>
#include <memory>

#include "tools/progress_bar.h"

namespace rrbench::tools {

BenchmarkSource OpenDerivingBenchmark(const std::filesystem::path& bench, const std::filesystem::path& derived_dir) {
  std::error_code error;
  if (std::filesystem::is_regular_file(bench / "benchmark.json", error)) return OpenBenchmark(bench, derived_dir);
  std::cerr << "rrbench: " << bench.string() << " has no benchmark.json: deriving episodes, events and visibility"
            << " of a plain BOP dataset into " << derived_dir.string() << "\n";
  SplitAnnotationOptions options;
  std::unique_ptr<ProgressBar> bar;
  options.progress = [&bar](int done, int total) {
    if (!bar) bar = std::make_unique<ProgressBar>("render ground truth");
    bar->Update(done, total, "images");
  };
  const BenchmarkSource source = OpenBenchmark(bench, derived_dir, options);
  if (bar) bar->Finish();
  return source;
}

}  // namespace rrbench::tools
