#pragma once

// The wall clock the trackers time their modules with (TrackResult::module_ms,
// RefineResult::stage_ms).

#include <chrono>

namespace rrbench {

using TimingClock = std::chrono::steady_clock;

/// Milliseconds elapsed since `start`.
inline double MillisecondsSince(TimingClock::time_point start) {
  return std::chrono::duration<double, std::milli>(TimingClock::now() - start).count();
}

}  // namespace rrbench
