#include "metrics/recovery_funnel.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench::metrics {

namespace {

// The window images of an event that have a ground-truth frame, with their results.
struct WindowFrame {
  const GtFrame* truth;
  const FrameResult* result;
};

const GtEpisode* FindEpisode(const GroundTruth& truth, const GtEvent& event) {
  for (const GtEpisode& episode : truth.episodes) {
    if (episode.scene_id == event.scene_id && episode.info.episode_id == event.info.episode_id) return &episode;
  }
  return nullptr;
}

std::vector<WindowFrame> Window(const GtEpisode& episode, const GtEvent& event, const MatchedResults& results,
                                int window) {
  std::vector<WindowFrame> frames;
  const int first = event.info.reappear_image, last = event.info.reappear_image + window - 1;
  for (const GtFrame& frame : episode.frames) {
    if (frame.im_id < first || frame.im_id > last) continue;
    const auto found = results.by_frame.find({episode.scene_id, episode.info.episode_id, frame.im_id});
    if (found == results.by_frame.end()) continue;
    const nlohmann::json& signals = found->second.signals;
    if (!signals.is_object() || !signals.contains("recovery")) continue;
    frames.push_back({&frame, &found->second});
  }
  return frames;
}

[[noreturn]] void Bad(const std::string& source, const WindowFrame& frame, const std::string& field,
                      const std::string& expected) {
  throw InputError(source, "scene " + std::to_string(frame.result->scene_id) + " image " +
                               std::to_string(frame.result->im_id) + ": signals.recovery." + field,
                   expected);
}

const nlohmann::json& Array(const nlohmann::json& parent, const char* key, const std::string& source,
                            const WindowFrame& frame) {
  if (!parent.is_object() || !parent.contains(key) || !parent.at(key).is_array()) Bad(source, frame, key, "an array");
  return parent.at(key);
}

Rigid3d ParsePose(const nlohmann::json& value, const std::string& field, const std::string& source,
                  const WindowFrame& frame) {
  const std::optional<Rigid3d> pose = ParseLoggedPose(value);
  if (!pose) Bad(source, frame, field, "6 finite numbers (rotation vector rad, translation m)");
  return *pose;
}

bool Flag(const nlohmann::json& entry, const char* key, const std::string& field, const std::string& source,
          const WindowFrame& frame) {
  if (!entry.contains(key) || !entry.at(key).is_boolean()) Bad(source, frame, field + "." + key, "true or false");
  return entry.at(key).get<bool>();
}

void AddOutcome(FunnelCounts& counts, const FunnelOutcome& outcome) {
  ++counts.events;
  counts.with_work += outcome.frames_with_work > 0;
  counts.region += outcome.region;
  counts.before += outcome.before;
  counts.after += outcome.after;
  counts.accepted += outcome.accepted;
}

nlohmann::ordered_json CountsToJson(const FunnelCounts& c) {
  return {{"events", c.events}, {"with_work", c.with_work}, {"region", c.region},
          {"before_refinement", c.before}, {"after_refinement", c.after}, {"accepted_correct", c.accepted}};
}

FunnelCounts CountsFromJson(const JsonReader& entry) {
  entry.RejectUnknownKeys({"events", "with_work", "region", "before_refinement", "after_refinement",
                           "accepted_correct"});
  FunnelCounts c;
  c.events = entry["events"].Int();
  c.with_work = entry["with_work"].Int();
  c.region = entry["region"].Int();
  c.before = entry["before_refinement"].Int();
  c.after = entry["after_refinement"].Int();
  c.accepted = entry["accepted_correct"].Int();
  return c;
}

}  // namespace

std::optional<Rigid3d> ParseLoggedPose(const nlohmann::json& value) {
  if (!value.is_array() || value.size() != 6) return std::nullopt;
  double numbers[6];
  for (int i = 0; i < 6; ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>())) return std::nullopt;
    numbers[i] = value[i].get<double>();
  }
  const Eigen::Vector3d rotation_vector(numbers[0], numbers[1], numbers[2]);
  const double angle = rotation_vector.norm();
  const Eigen::Matrix3d rotation = angle > 0.0 ? Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix()
                                               : Eigen::Matrix3d::Identity();
  return Rigid3d(rotation, Eigen::Vector3d(numbers[3], numbers[4], numbers[5]));
}

void FunnelOptions::Check() const {
  if (window < 1) throw InputError("", "event window", "at least 1 frame");
  if (!(region_iou > 0.0 && region_iou <= 1.0)) throw InputError("", "funnel region IoU", "a share in (0, 1]");
  if (!(threshold_fraction > 0.0) || !std::isfinite(threshold_fraction)) {
    throw InputError("", "threshold fraction", "a finite share of the diameter > 0");
  }
}

double BoxIou(const std::array<int, 4>& a, const std::array<int, 4>& b) {
  if (a[2] <= 0 || a[3] <= 0 || b[2] <= 0 || b[3] <= 0) return 0.0;
  const double width = std::min(a[0] + a[2], b[0] + b[2]) - std::max(a[0], b[0]);
  const double height = std::min(a[1] + a[3], b[1] + b[3]) - std::max(a[1], b[1]);
  if (width <= 0.0 || height <= 0.0) return 0.0;
  const double intersection = width * height;
  return intersection / (double(a[2]) * a[3] + double(b[2]) * b[3] - intersection);
}

bool AddSBelow(const ModelPoints& model, const Rigid3d& gt_cam_from_obj, const Rigid3d& estimate_cam_from_obj,
               double threshold) {
  // ADD-S <= ADD: a cheap ADD below the threshold decides. Otherwise the nearest distances are
  // summed until their total passes threshold * n (every later term is >= 0).
  if (Add(model, gt_cam_from_obj, estimate_cam_from_obj) < threshold) return true;
  const Rigid3d obj_from_estimate = estimate_cam_from_obj.Inverse();
  const double limit = threshold * model.size();
  double sum = 0.0;
  for (const Eigen::Vector3d& point : model.points()) {
    const Eigen::Vector3d query = obj_from_estimate * (gt_cam_from_obj * point);
    sum += std::sqrt(model.NearestSquaredDistance(query));
    if (sum >= limit) return false;
  }
  return sum < limit;
}

std::set<int> FunnelObjects(const GroundTruth& truth, const MatchedResults& results, const FunnelOptions& options) {
  std::set<int> objects;
  for (const GtEvent& event : truth.events) {
    const GtEpisode* episode = FindEpisode(truth, event);
    if (episode && !Window(*episode, event, results, options.window).empty()) objects.insert(episode->info.obj_id);
  }
  return objects;
}

RecoveryFunnel ComputeRecoveryFunnel(const GroundTruth& truth, const std::map<int, ObjectModel>& models,
                                     const MatchedResults& results, const FunnelOptions& options,
                                     const std::string& source) {
  options.Check();
  RecoveryFunnel funnel;
  for (const std::string& family : truth.families) funnel.families[family] = FunnelCounts{};
  for (const GtEvent& event : truth.events) {
    FunnelOutcome outcome;
    outcome.scene_id = event.scene_id;
    outcome.event_id = event.info.event_id;
    outcome.family = event.family;
    const GtEpisode* episode = FindEpisode(truth, event);
    const std::vector<WindowFrame> window =
        episode ? Window(*episode, event, results, options.window) : std::vector<WindowFrame>{};
    if (!window.empty()) {
      const auto model = models.find(episode->info.obj_id);
      if (model == models.end()) throw InputError("", "models", "a model of obj_id " + std::to_string(episode->info.obj_id));
      const double threshold = options.threshold_fraction * model->second.diameter;
      for (const WindowFrame& frame : window) {
        const nlohmann::json& log = frame.result->signals.at("recovery");
        ++outcome.frames_with_work;
        for (const nlohmann::json& region : Array(log, "regions", source, frame)) {
          const nlohmann::json box = region.is_object() && region.contains("box") ? region.at("box") : nlohmann::json();
          if (!box.is_array() || box.size() != 4 || !std::all_of(box.begin(), box.end(), [](const nlohmann::json& v) {
                return v.is_number_integer();
              })) {
            Bad(source, frame, "regions.box", "4 integers [x, y, width, height]");
          }
          const std::array<int, 4> rect = {box[0].get<int>(), box[1].get<int>(), box[2].get<int>(), box[3].get<int>()};
          if (BoxIou(rect, frame.truth->bbox_visib) >= options.region_iou) outcome.region = true;
        }
        for (const nlohmann::json& hypothesis : Array(log, "hypotheses", source, frame)) {
          if (!hypothesis.is_object()) Bad(source, frame, "hypotheses", "objects");
          ++outcome.hypotheses;
          const Rigid3d initial = ParsePose(hypothesis.value("initial", nlohmann::json()), "hypotheses.initial", source, frame);
          const Rigid3d refined = ParsePose(hypothesis.value("refined", nlohmann::json()), "hypotheses.refined", source, frame);
          const bool accepted = Flag(hypothesis, "accepted", "hypotheses", source, frame);
          const Rigid3d& gt = frame.truth->cam_from_obj;
          if (!outcome.before) outcome.before = AddSBelow(model->second.points, gt, initial, threshold);
          const bool refined_correct =
              (!outcome.after || accepted) && AddSBelow(model->second.points, gt, refined, threshold);
          outcome.after = outcome.after || refined_correct;
          if (accepted && refined_correct) outcome.accepted = true;
        }
      }
    }
    AddOutcome(funnel.all, outcome);
    AddOutcome(funnel.families[outcome.family], outcome);
    funnel.outcomes.push_back(outcome);
  }
  return funnel;
}

nlohmann::ordered_json FunnelToJson(const RecoveryFunnel& funnel, const std::vector<std::string>& families) {
  nlohmann::ordered_json document;
  document["all"] = CountsToJson(funnel.all);
  nlohmann::ordered_json by_family = nlohmann::ordered_json::object();
  for (const std::string& family : families) {
    const auto found = funnel.families.find(family);
    if (found != funnel.families.end()) by_family[family] = CountsToJson(found->second);
  }
  document["families"] = by_family;
  nlohmann::ordered_json outcomes = nlohmann::ordered_json::array();
  for (const FunnelOutcome& o : funnel.outcomes) {
    outcomes.push_back({{"scene_id", o.scene_id}, {"event_id", o.event_id}, {"family", o.family},
                        {"frames_with_work", o.frames_with_work}, {"hypotheses", o.hypotheses},
                        {"region", o.region}, {"before_refinement", o.before}, {"after_refinement", o.after},
                        {"accepted_correct", o.accepted}});
  }
  document["outcomes"] = outcomes;
  return document;
}

RecoveryFunnel FunnelCountsFromJson(const nlohmann::json& document, const std::string& file) {
  const JsonReader root(document, file, "recovery_funnel");
  RecoveryFunnel funnel;
  funnel.all = CountsFromJson(root["all"]);
  root["families"].ExpectObject();
  for (const auto& item : document.at("families").items()) {
    funnel.families[item.key()] = CountsFromJson(root["families"][item.key()]);
  }
  return funnel;
}

}  // namespace rrbench::metrics
