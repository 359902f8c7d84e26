#include "tools/tracker_plugins.h"

#include <dlfcn.h>

#include <cstdlib>

#include "dataset/core/input_error.h"
#include "tracker/factory/tracker_registry.h"

namespace rrbench::tools {

std::vector<std::string> LoadTrackerPlugins() {
  std::vector<std::string> loaded;
  const char* variable = std::getenv("RRBENCH_PLUGINS");
  if (!variable) return loaded;
  const std::string list = variable;
  size_t begin = 0;
  while (begin <= list.size()) {
    const size_t end = std::min(list.find(':', begin), list.size());
    const std::string path = list.substr(begin, end - begin);
    begin = end + 1;
    if (path.empty()) continue;
    // RTLD_LOCAL: the plugin's own copy of the rrbench libraries stays private to it; it reaches
    // this program's registry only through the reference it is handed.
    void* library = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!library) {
      const char* error = ::dlerror();
      throw InputError(path, "RRBENCH_PLUGINS", std::string("a shared library that loads (") + (error ? error : "?") + ")");
    }
    using AbiFunction = int (*)();
    using RegisterFunction = void (*)(TrackerRegistry&);
    const auto abi = reinterpret_cast<AbiFunction>(::dlsym(library, "rrbench_tracker_plugin_abi"));
    const auto add = reinterpret_cast<RegisterFunction>(::dlsym(library, "rrbench_register_trackers"));
    if (!abi || !add) {
      throw InputError(path, "RRBENCH_PLUGINS", "a tracker plugin (RRBENCH_TRACKER_PLUGIN's entry points)");
    }
    if (abi() != kTrackerPluginAbi) {
      throw InputError(path, "rrbench_tracker_plugin_abi",
                       "plugin ABI " + std::to_string(kTrackerPluginAbi) + " (got " + std::to_string(abi()) +
                           "; rebuild the plugin against this rrbench)");
    }
    add(TrackerRegistry::Global());
    loaded.push_back(path);
  }
  return loaded;
}

}  // namespace rrbench::tools
