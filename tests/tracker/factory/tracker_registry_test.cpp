#include <algorithm>
#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"
#include "tracker/factory/tracker_factory.h"
#include "tracker/factory/tracker_registry.h"

namespace rrbench {
namespace {

/// Returns the first frame's pose every frame, with the configured score.
class FixedTracker : public Tracker {
 public:
  FixedTracker(const TrackerInit& init, double score) : pose_(init.cam_from_obj), score_(score) {}
  std::string name() const override { return "fixed_for_test"; }
  TrackResult Track(const Frame&) override {
    TrackResult result;
    result.cam_from_obj = pose_;
    result.score = score_;
    return result;
  }

 private:
  Rigid3d pose_;
  double score_;
};

TrackerType FixedType(const std::string& name) {
  TrackerType type;
  type.name = name;
  type.description = "test";
  type.resolve = [](const nlohmann::json& options, const std::string& source) {
    nlohmann::json resolved = {{"score", 0.5}};
    for (const auto& [key, value] : options.items()) {
      if (key != "score" || !value.is_number()) throw InputError(source, key, "score (a number)");
      resolved["score"] = value;
    }
    return resolved;
  };
  type.make = [](const ObjectModel&, const TrackerInit& init, const nlohmann::json& resolved) {
    return std::make_unique<FixedTracker>(init, resolved.at("score").get<double>());
  };
  return type;
}

TEST_CASE("A tracker type from outside is made by name like a built-in one", "[tracker_registry]") {
  TrackerRegistry& registry = TrackerRegistry::Global();
  if (!registry.Find("fixed_for_test")) registry.Add(FixedType("fixed_for_test"), "test");
  const std::vector<std::string> known = TrackerFactory::KnownTypes();
  CHECK(std::find(known.begin(), known.end(), "fixed_for_test") != known.end());
  CHECK(std::find(known.begin(), known.end(), "rrtrack") != known.end());

  const TrackerFactory factory({{"type", "fixed_for_test"}, {"score", 0.25}}, "config.json");
  CHECK(factory.type() == "fixed_for_test");
  CHECK(factory.resolved_config() == nlohmann::json({{"score", 0.25}, {"type", "fixed_for_test"}}));
  ObjectModel object;
  CHECK(factory.ViewpointModelFor(object) == nullptr);  // it has no viewpoint_model
  TrackerInit init;
  init.cam_from_obj.translation = {0.1, 0.2, 0.5};
  const std::unique_ptr<Tracker> tracker = factory.Make(object, init);
  const TrackResult result = tracker->Track(Frame{});
  REQUIRE(result.cam_from_obj.has_value());
  CHECK(result.cam_from_obj->translation == init.cam_from_obj.translation);
  CHECK(result.score == 0.25);

  // Its options are checked by its resolve, with the config's name in the message.
  CHECK_THROWS_WITH(TrackerFactory({{"type", "fixed_for_test"}, {"speed", 1}}, "config.json"),
                    Catch::Contains("config.json") && Catch::Contains("speed"));
  // Taken and built-in names, and a type without make, are refused.
  CHECK_THROWS_AS(registry.Add(FixedType("fixed_for_test"), "again"), InputError);
  CHECK_THROWS_AS(registry.Add(FixedType("rrtrack"), "builtin"), InputError);
  TrackerType incomplete = FixedType("incomplete_for_test");
  incomplete.make = nullptr;
  CHECK_THROWS_AS(registry.Add(incomplete, "incomplete"), InputError);
  CHECK(registry.Find("incomplete_for_test") == nullptr);
}

}  // namespace
}  // namespace rrbench
