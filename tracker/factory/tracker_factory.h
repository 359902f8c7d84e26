#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tracker/detect/template_bank.h"
#include "tracker/core/tracker.h"
#include "tracker/refine/viewpoint_model.h"

namespace rrbench {

/// Makes trackers from a JSON config: {"type": NAME, ...options of that type}. A thin layer over
/// the trackers' constructors. Thread-safe: one factory serves parallel episodes, and builds or
/// loads each object's viewpoint model once (cached under `cache_dir` when it is set).
class TrackerFactory {
 public:
  /// Throws InputError naming `source` for a missing or unknown "type" (listing the known ones)
  /// or for an unknown or ill-typed option.
  TrackerFactory(const nlohmann::json& config, const std::string& source,
                 std::filesystem::path cache_dir = {});

  /// The built-in types in the paper's table order: "poseonly" (FoundationPose's tracking
  /// mode), "gigapose", "rgbtrack", "rrtrack".
  static std::vector<std::string> BuiltInTypes();
  /// BuiltInTypes(), then the types added to TrackerRegistry::Global() (sorted).
  static std::vector<std::string> KnownTypes();

  const std::string& type() const { return type_; }
  /// The config with every option, defaults filled in (what `rrbench track` writes beside results).
  const nlohmann::json& resolved_config() const { return resolved_; }

  /// The viewpoint model of `object` for this config (nullptr for a tracker type from outside
  /// whose resolved config has no "viewpoint_model"): memoised by object name and mesh hash,
  /// loaded from or written to `cache_dir`/<name>_<hash>.vpm when cache_dir is set.
  std::shared_ptr<const ViewpointModel> ViewpointModelFor(const ObjectModel& object) const;

  /// RRTrack's offline template bank of `object` for a camera of focal length `intrinsics.fx`:
  /// memoised by object name, mesh hash and focal length (built once, shared by episodes).
  std::shared_ptr<const TemplateBank> OfflineBankFor(const ObjectModel& object,
                                                     const Intrinsics& intrinsics) const;
  /// A tracker initialised with `init` (the only ground truth it receives).
  std::unique_ptr<Tracker> Make(const ObjectModel& object, const TrackerInit& init) const;

 private:
  std::string type_;
  nlohmann::json resolved_;
  std::filesystem::path cache_dir_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const ViewpointModel>> models_;
  mutable std::map<std::string, std::shared_ptr<const TemplateBank>> banks_;
};

}  // namespace rrbench
