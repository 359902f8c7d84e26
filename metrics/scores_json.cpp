#include "metrics/scores_json.h"

#include <cmath>

#include "dataset/core/json_io.h"

namespace rrbench::metrics {

namespace {

nlohmann::ordered_json Value(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json AccuracyToJson(const AccuracyScores& s) {
  return {{"frames", s.frames},
          {"missing", s.missing},
          {"add_auc", Value(s.add_auc)},
          {"add_ar", Value(s.add_ar)},
          {"adds_auc", Value(s.adds_auc)},
          {"adds_ar", Value(s.adds_ar)},
          {"add_auc_absolute", Value(s.add_auc_absolute)},
          {"adds_auc_absolute", Value(s.adds_auc_absolute)},
          {"add_auc_ycbv", Value(s.add_auc_ycbv)},
          {"adds_auc_ycbv", Value(s.adds_auc_ycbv)}};
}

nlohmann::ordered_json EventsToJson(const EventScores& s) {
  return {{"events", s.events},
          {"successes", s.successes},
          {"success_rate", Value(s.success_rate)},
          {"post_add", Value(s.post_add)},
          {"post_adds", Value(s.post_adds)},
          {"median_delay", Value(s.median_delay)}};
}

nlohmann::ordered_json HonestyToJson(const StateHonesty& s) {
  return {{"frames", s.frames},
          {"cells", {{"correct_confident", s.correct_confident},
                     {"correct_lost", s.correct_lost},
                     {"wrong_confident", s.wrong_confident},
                     {"wrong_lost", s.wrong_lost},
                     {"absent_confident", s.absent_confident},
                     {"absent_lost", s.absent_lost}}},
          {"silent_failure_rate", Value(s.silent_failure_rate)},
          {"ghost_rate", Value(s.ghost_rate)},
          {"false_loss_rate", Value(s.false_loss_rate)},
          {"stretches", s.stretches},
          {"detected_stretches", s.detected_stretches},
          {"median_detection_delay", Value(s.median_detection_delay)}};
}

}  // namespace

nlohmann::ordered_json ScoreOptionsToJson(const ScoreOptions& options) {
  return {{"visib_threshold", options.visib_threshold},
          {"threshold_fraction", options.threshold_fraction},
          {"absolute_threshold_m", options.absolute_threshold},
          {"auc_method", AucMethodName(options.auc_method)},
          {"event_window", options.events.window},
          {"event_post_window", options.events.post_window},
          {"event_success_point_recall", options.events.success_point_recall}};
}

ScoreOptions ScoreOptionsFromJson(const nlohmann::json& document, const std::string& file) {
  const JsonReader options(document, file, "options");
  options.RejectUnknownKeys({"visib_threshold", "threshold_fraction", "absolute_threshold_m", "auc_method",
                             "event_window", "event_post_window", "event_success_point_recall"});
  ScoreOptions parsed;
  parsed.visib_threshold = options["visib_threshold"].Number();
  parsed.threshold_fraction = options["threshold_fraction"].Number();
  parsed.absolute_threshold = options["absolute_threshold_m"].Number();
  parsed.auc_method = ParseAucMethod(options["auc_method"].String(), file + ": options.auc_method");
  parsed.events.window = options["event_window"].Int();
  parsed.events.post_window = options["event_post_window"].Int();
  parsed.events.success_point_recall = options["event_success_point_recall"].Number();
  return parsed;
}

nlohmann::ordered_json ScoresToJson(const MethodScores& scores, const std::map<std::string, RuntimeGroup>& runtime) {
  nlohmann::ordered_json document;
  document["method"] = scores.method;
  document["units"] = "scores in percent, fps in Hz, delay in frames";
  document["options"] = ScoreOptionsToJson(scores.options);
  document["mean"] = AccuracyToJson(scores.mean);
  document["mean"]["fps"] = Value(scores.mean_fps);
  nlohmann::ordered_json families = nlohmann::ordered_json::object();
  for (const std::string& family : scores.families) {
    nlohmann::ordered_json entry = nlohmann::ordered_json::object();
    const auto accuracy = scores.family_scores.find(family);
    if (accuracy != scores.family_scores.end()) entry = AccuracyToJson(accuracy->second);
    const auto fps = scores.family_fps.find(family);
    entry["fps"] = fps == scores.family_fps.end() ? nlohmann::ordered_json(nullptr) : Value(fps->second.fps);
    entry["timed_frames"] = fps == scores.family_fps.end() ? 0 : fps->second.frames;
    families[family] = entry;
  }
  document["families"] = families;
  nlohmann::ordered_json objects = nlohmann::ordered_json::object();
  for (const auto& [obj_id, accuracy] : scores.objects) {
    nlohmann::ordered_json entry;
    entry["name"] = scores.object_names.count(obj_id) ? scores.object_names.at(obj_id) : std::to_string(obj_id);
    entry["family"] = scores.object_families.count(obj_id) ? scores.object_families.at(obj_id) : "";
    entry.update(AccuracyToJson(accuracy));
    objects[std::to_string(obj_id)] = entry;
  }
  document["objects"] = objects;
  nlohmann::ordered_json events;
  events["all"] = EventsToJson(scores.events);
  nlohmann::ordered_json by_family = nlohmann::ordered_json::object(), by_kind = nlohmann::ordered_json::object();
  for (const auto& [family, s] : scores.family_events) by_family[family] = EventsToJson(s);
  for (const auto& [kind, s] : scores.kind_events) by_kind[kind] = EventsToJson(s);
  events["families"] = by_family;
  events["kinds"] = by_kind;
  nlohmann::ordered_json outcomes = nlohmann::ordered_json::array();
  for (const EventOutcome& o : scores.event_outcomes) {
    outcomes.push_back({{"scene_id", o.scene_id},
                        {"event_id", o.event_id},
                        {"episode_id", o.episode_id},
                        {"obj_id", o.obj_id},
                        {"family", o.family},
                        {"kind", o.kind},
                        {"reappear_image", o.reappear_image},
                        {"success", o.success},
                        {"success_image", o.success_image},
                        {"delay", o.delay},
                        {"post_add", 100.0 * o.post_add},
                        {"post_adds", 100.0 * o.post_adds},
                        {"post_frames", o.post_frames}});
  }
  events["outcomes"] = outcomes;
  document["events"] = events;
  nlohmann::ordered_json honesty;
  honesty["mean"] = HonestyToJson(scores.mean_honesty);
  nlohmann::ordered_json honesty_families = nlohmann::ordered_json::object();
  for (const std::string& family : scores.families) {
    const auto found = scores.family_honesty.find(family);
    if (found != scores.family_honesty.end()) honesty_families[family] = HonestyToJson(found->second);
  }
  honesty["families"] = honesty_families;
  document["state_honesty"] = honesty;
  nlohmann::ordered_json runtime_json = nlohmann::ordered_json::object();
  for (const auto& [name, group] : runtime) {
    runtime_json[name] = {{"frames", group.frames}, {"mean_total_ms", group.mean_total_ms},
                          {"mean_module_ms", group.mean_module_ms}};
  }
  document["runtime"] = runtime_json;
  return document;
}

std::map<std::string, RuntimeGroup> RuntimeFromJson(const nlohmann::json& document, const std::string& file) {
  std::map<std::string, RuntimeGroup> runtime;
  const JsonReader root(document, file, "runtime");
  root.ExpectObject();
  for (const auto& item : document.items()) {
    const JsonReader entry = root[item.key()];
    RuntimeGroup group;
    group.frames = entry["frames"].Int();
    group.mean_total_ms = entry["mean_total_ms"].Number();
    entry["mean_module_ms"].ExpectObject();
    for (const auto& module : item.value()["mean_module_ms"].items()) {
      group.mean_module_ms[module.key()] = entry["mean_module_ms"][module.key()].Number();
    }
    runtime[item.key()] = group;
  }
  return runtime;
}

}  // namespace rrbench::metrics
