#include "register_tracker.h"

#include "depth_centroid_tracker.h"

namespace custom {

rrbench::TrackerType DepthCentroidType() {
  rrbench::TrackerType type;
  type.name = "depth_centroid";
  type.description = "examples/custom_tracker: the first rotation, moved with the depth centroid";
  type.resolve = [](const nlohmann::json& options, const std::string& source) {
    return DepthCentroidOptions::FromJson(options, source).ToJson();
  };
  type.make = [](const rrbench::ObjectModel& object, const rrbench::TrackerInit& init, const nlohmann::json& resolved) {
    return std::make_unique<DepthCentroidTracker>(object, init, DepthCentroidOptions::FromJson(resolved, "resolved"));
  };
  return type;
}

}  // namespace custom
