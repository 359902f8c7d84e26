// The plugin: `RRBENCH_PLUGINS=.../libdepth_centroid_plugin.so rrbench track --tracker depth_centroid ...`
#include "register_tracker.h"

RRBENCH_TRACKER_PLUGIN(registry) { registry.Add(custom::DepthCentroidType(), "libdepth_centroid_plugin.so"); }
