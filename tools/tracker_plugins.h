#pragma once

#include <string>
#include <vector>

namespace rrbench::tools {

/// Loads the tracker plugins named by the environment variable RRBENCH_PLUGINS (paths of shared
/// libraries separated by ':'), before the command line is built, so that their trackers appear
/// in `rrbench track --help` and `--tracker NAME` works in `track`, `run` and `bench track`.
/// Each library must define the entry points of RRBENCH_TRACKER_PLUGIN
/// (tracker/factory/tracker_registry.h) with the same kTrackerPluginAbi. Throws InputError
/// naming the library (and dlerror's text) when it does not load, lacks an entry point, has
/// another ABI or registers a name that is taken. Returns the paths loaded.
std::vector<std::string> LoadTrackerPlugins();

}  // namespace rrbench::tools
