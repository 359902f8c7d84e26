#pragma once

#include <map>
#include <string>
#include <vector>

#include "dataset/bop/results_io.h"

namespace rrbench::metrics {

/// Mean per-frame cost of each tracker module (the paper's runtime breakdown), from the
/// per-module timings of the per-frame JSONL. A module that did not run in a frame counts 0 ms
/// for that frame, so the modules of a group add up to its mean frame time.
struct RuntimeGroup {
  int frames = 0;
  double mean_total_ms = 0.0;                    ///< mean of time_s * 1000 over frames with a time
  std::map<std::string, double> mean_module_ms;  ///< module -> mean ms per frame of the group
};

/// Groups: "all" and one per tracker state ("tracking", "lost", "recovery", ...; frames without
/// a state go to "all" only). Empty when no result has module timings.
std::map<std::string, RuntimeGroup> ComputeRuntimeBreakdown(const std::vector<FrameResult>& results);

}  // namespace rrbench::metrics
