#pragma once

#include "tracker/factory/tracker_registry.h"

namespace custom {

/// The tracker type "depth_centroid" for rrbench's TrackerRegistry: added by the plugin
/// (plugin.cpp) when rrbench loads it, or by a program that links rrbench (score_benchmark.cpp).
rrbench::TrackerType DepthCentroidType();

}  // namespace custom
