#pragma once

// The wall clock the trackers time their modules with (TrackResult::module_ms,
// RefineResult::stage_ms).

#include <chrono>
#include <map>
#include <string>

namespace rrbench {

using TimingClock = std::chrono::steady_clock;

/// Milliseconds elapsed since `start`.
inline double MillisecondsSince(TimingClock::time_point start) {
  return std::chrono::duration<double, std::milli>(TimingClock::now() - start).count();
}

/// Adds the time since `start` to `module_ms[name]` (TrackResult::module_ms).
inline void Charge(std::map<std::string, double>& module_ms, const std::string& name, TimingClock::time_point start) {
  module_ms[name] += MillisecondsSince(start);
}

}  // namespace rrbench
