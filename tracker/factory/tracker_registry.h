#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/core/tracker.h"

namespace rrbench {

/// A tracker type from outside rrbench, which TrackerFactory makes by name like its own: added by
/// a plugin that `rrbench` loads (RRBENCH_PLUGINS, docs/custom_tracker.md) or by a program that
/// links the rrbench libraries and calls TrackerRegistry::Global().Add before it builds a factory.
struct TrackerType {
  std::string name;         ///< the `--tracker` NAME: non-empty, not a built-in type
  std::string description;  ///< one line, for `rrbench track --help`
  /// The options (the config without "type") with every default filled in, as written beside
  /// results; throws InputError naming `source` for an unknown or ill-typed option.
  std::function<nlohmann::json(const nlohmann::json& options, const std::string& source)> resolve;
  /// A tracker of `object` initialised with `init` (the only ground truth it receives), from the
  /// options `resolve` returned.
  std::function<std::unique_ptr<Tracker>(const ObjectModel& object, const TrackerInit& init,
                                         const nlohmann::json& resolved)>
      make;
};

/// The tracker types added from outside. Thread-safe. Its members are virtual so that a plugin,
/// which links its own copy of the rrbench libraries, calls the registry of the program that
/// loaded it through the object it is handed.
class TrackerRegistry {
 public:
  /// The process's registry, which TrackerFactory reads.
  static TrackerRegistry& Global();
  virtual ~TrackerRegistry() = default;

  /// Adds `type`; throws InputError(`source`, "name", ...) for an empty name, a missing
  /// resolve or make, or a name already taken (built-in or added).
  virtual void Add(TrackerType type, const std::string& source = "");
  /// The added type called `name`, or nullptr.
  virtual const TrackerType* Find(const std::string& name) const;
  /// Names of the added types, sorted.
  virtual std::vector<std::string> Names() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const TrackerType>> types_;
};

/// The version of the plugin interface: TrackerType, TrackerRegistry, Tracker and the types they
/// pass. A plugin reports the value it was compiled with (RRBENCH_TRACKER_PLUGIN) and is refused
/// when it differs from the loading program's.
constexpr int kTrackerPluginAbi = 1;

}  // namespace rrbench

/// Defines a plugin's entry points: `RRBENCH_TRACKER_PLUGIN(registry) { registry.Add({...}); }`
/// in one source file of a shared library (CMake: add_library(NAME MODULE ...)).
#define RRBENCH_TRACKER_PLUGIN(registry)                                                         \
  extern "C" int rrbench_tracker_plugin_abi() { return ::rrbench::kTrackerPluginAbi; }          \
  extern "C" void rrbench_register_trackers(::rrbench::TrackerRegistry& registry)
