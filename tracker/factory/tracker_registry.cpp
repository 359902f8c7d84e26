#include "tracker/factory/tracker_registry.h"

#include <algorithm>

#include "dataset/core/input_error.h"
#include "tracker/factory/tracker_factory.h"

namespace rrbench {

TrackerRegistry& TrackerRegistry::Global() {
  static TrackerRegistry registry;
  return registry;
}

void TrackerRegistry::Add(TrackerType type, const std::string& source) {
  if (type.name.empty()) throw InputError(source, "name", "a non-empty tracker name");
  const std::vector<std::string> built_in = TrackerFactory::BuiltInTypes();
  if (std::find(built_in.begin(), built_in.end(), type.name) != built_in.end()) {
    throw InputError(source, "name", "a name that is not a built-in tracker's (got \"" + type.name + "\")");
  }
  if (!type.resolve || !type.make) throw InputError(source, type.name, "both resolve and make");
  std::lock_guard<std::mutex> lock(mutex_);
  if (types_.count(type.name)) {
    throw InputError(source, "name", "a name not yet registered (\"" + type.name + "\" is, by another plugin?)");
  }
  const std::string name = type.name;
  types_[name] = std::make_shared<const TrackerType>(std::move(type));
}

const TrackerType* TrackerRegistry::Find(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = types_.find(name);
  return found == types_.end() ? nullptr : found->second.get();
}

std::vector<std::string> TrackerRegistry::Names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [name, type] : types_) names.push_back(name);
  return names;
}

}  // namespace rrbench
