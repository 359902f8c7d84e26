#include "tracker/factory/tracker_factory.h"

#include <cstdio>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"
#include "tracker/baselines/gigapose_tracker.h"
#include "tracker/baselines/poseonly_tracker.h"
#include "tracker/baselines/rgbtrack_tracker.h"
#include "tracker/factory/tracker_registry.h"
#include "tracker/rrtrack/rrtrack_tracker.h"

namespace rrbench {
namespace {

std::string JoinedTypes() {
  std::string joined;
  for (const std::string& type : TrackerFactory::KnownTypes()) joined += (joined.empty() ? "" : ", ") + type;
  return joined;
}

nlohmann::json WithoutType(const nlohmann::json& config) {
  nlohmann::json options = config;
  options.erase("type");
  return options;
}

}  // namespace

std::vector<std::string> TrackerFactory::BuiltInTypes() { return {"poseonly", "gigapose", "rgbtrack", "rrtrack"}; }

std::vector<std::string> TrackerFactory::KnownTypes() {
  std::vector<std::string> types = BuiltInTypes();
  for (const std::string& name : TrackerRegistry::Global().Names()) types.push_back(name);
  return types;
}

TrackerFactory::TrackerFactory(const nlohmann::json& config, const std::string& source,
                               std::filesystem::path cache_dir)
    : cache_dir_(std::move(cache_dir)) {
  const JsonReader reader(config, source);
  reader.ExpectObject();
  if (!reader.Has("type")) reader.Fail("a \"type\" (one of: " + JoinedTypes() + ")");
  type_ = reader["type"].String();
  if (type_ == "poseonly") {
    resolved_ = PoseOnlyOptions::FromJson(WithoutType(config), source).ToJson();
  } else if (type_ == "gigapose") {
    resolved_ = GigaPoseOptions::FromJson(WithoutType(config), source).ToJson();
  } else if (type_ == "rgbtrack") {
    resolved_ = RGBTrackOptions::FromJson(WithoutType(config), source).ToJson();
  } else if (type_ == "rrtrack") {
    resolved_ = RRTrackOptions::FromJson(WithoutType(config), source).ToJson();
  } else if (const TrackerType* external = TrackerRegistry::Global().Find(type_)) {
    resolved_ = external->resolve(WithoutType(config), source);
    if (!resolved_.is_object()) throw InputError(source, type_, "resolve to return a JSON object of options");
  } else {
    throw InputError(source, "type", "one of: " + JoinedTypes() + " (got \"" + type_ + "\")");
  }
  resolved_["type"] = type_;
}

std::shared_ptr<const ViewpointModel> TrackerFactory::ViewpointModelFor(const ObjectModel& object) const {
  if (!resolved_.contains("viewpoint_model")) return nullptr;  // a tracker from outside without one
  const ViewpointModelOptions options =
      ViewpointModelOptions::FromJson(resolved_.at("viewpoint_model"), "resolved: viewpoint_model");
  char hash[17];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(MeshHash(object.mesh)));
  const std::string key = object.name + "_" + hash;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = models_.find(key);
  if (found != models_.end()) return found->second;
  std::shared_ptr<const ViewpointModel> model;
  if (cache_dir_.empty()) {
    model = std::make_shared<const ViewpointModel>(ViewpointModel::Build(object.mesh, options));
  } else {
    model = std::make_shared<const ViewpointModel>(
        LoadOrBuildViewpointModel(object.mesh, options, cache_dir_ / (key + ".vpm")));
  }
  models_[key] = model;
  return model;
}

std::unique_ptr<Tracker> TrackerFactory::Make(const ObjectModel& object, const TrackerInit& init) const {
  if (type_ == "poseonly") {
    const PoseOnlyOptions options = PoseOnlyOptions::FromJson(WithoutType(resolved_), "resolved");
    return std::make_unique<PoseOnlyTracker>(object, init, options, ViewpointModelFor(object));
  }
  if (type_ == "gigapose") {
    const GigaPoseOptions options = GigaPoseOptions::FromJson(WithoutType(resolved_), "resolved");
    return std::make_unique<GigaPoseTracker>(object, init, options, ViewpointModelFor(object),
                                             OfflineBankFor(object, init.frame.intrinsics));
  }
  if (type_ == "rgbtrack") {
    const RGBTrackOptions options = RGBTrackOptions::FromJson(WithoutType(resolved_), "resolved");
    return std::make_unique<RGBTrackTracker>(object, init, options, ViewpointModelFor(object));
  }
  if (type_ == "rrtrack") {
    const RRTrackOptions options = RRTrackOptions::FromJson(WithoutType(resolved_), "resolved");
    std::shared_ptr<const TemplateBank> bank;
    if (options.use_recovery) bank = OfflineBankFor(object, init.frame.intrinsics);
    return std::make_unique<RRTrackTracker>(object, init, options, ViewpointModelFor(object), bank);
  }
  if (const TrackerType* external = TrackerRegistry::Global().Find(type_)) {
    return external->make(object, init, WithoutType(resolved_));
  }
  throw InputError("", "type", "one of: " + JoinedTypes());
}

std::shared_ptr<const TemplateBank> TrackerFactory::OfflineBankFor(const ObjectModel& object,
                                                                    const Intrinsics& intrinsics) const {
  const TemplateBankOptions options =
      TemplateBankOptions::FromJson(resolved_.at("template_bank"), "resolved: template_bank");
  char key[64];
  std::snprintf(key, sizeof(key), "_%016llx_%.3f", static_cast<unsigned long long>(MeshHash(object.mesh)),
                intrinsics.fx);
  const std::string name = object.name + key;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = banks_.find(name);
    if (found != banks_.end()) return found->second;
  }
  // Built outside the lock (parallel episodes of other objects go on); a race builds twice and
  // keeps the first, which is the same bank.
  auto bank = std::make_shared<const TemplateBank>(TemplateBank::BuildOffline(object.mesh, intrinsics, options));
  std::lock_guard<std::mutex> lock(mutex_);
  return banks_.emplace(name, std::move(bank)).first->second;
}

}  // namespace rrbench
