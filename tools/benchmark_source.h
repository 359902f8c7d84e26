#pragma once

#include <filesystem>

#include "dataset/annotation/split_annotation.h"

namespace rrbench::tools {

/// OpenBenchmark for the command line: a benchmark folder as it is; a plain BOP dataset or
/// split derived into `derived_dir`, with a progress bar while images are rendered and one line
/// on stderr saying what was derived and where.
BenchmarkSource OpenDerivingBenchmark(const std::filesystem::path& bench, const std::filesystem::path& derived_dir);

}  // namespace rrbench::tools
