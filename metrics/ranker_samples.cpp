#include "metrics/ranker_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dataset/core/input_error.h"
#include "metrics/recovery_funnel.h"

namespace rrbench::metrics {

namespace {

const nlohmann::json* RecoveryLog(const FrameResult& result) {
  if (!result.signals.is_object() || !result.signals.contains("recovery")) return nullptr;
  return &result.signals.at("recovery");
}

[[noreturn]] void Bad(const std::string& source, const FrameResult& result, const std::string& field,
                      const std::string& expected) {
  throw InputError(source, "scene " + std::to_string(result.scene_id) + " image " + std::to_string(result.im_id) +
                               ": signals.recovery." + field,
                   expected);
}

double Number(const nlohmann::json& object, const char* key, const std::string& field, const std::string& source,
              const FrameResult& result) {
  if (!object.is_object() || !object.contains(key) || !object.at(key).is_number() ||
      !std::isfinite(object.at(key).get<double>())) {
    Bad(source, result, field + "." + key, "a finite number");
  }
  return object.at(key).get<double>();
}

}  // namespace

std::set<int> RankerSampleObjects(const GroundTruth& truth, const MatchedResults& results) {
  std::set<int> objects;
  for (const GtEpisode& episode : truth.episodes) {
    for (const GtFrame& frame : episode.frames) {
      const auto found = results.by_frame.find({episode.scene_id, episode.info.episode_id, frame.im_id});
      if (found != results.by_frame.end() && RecoveryLog(found->second)) {
        objects.insert(episode.info.obj_id);
        break;
      }
    }
  }
  return objects;
}

std::vector<RankerSample> LabelRankerSamples(const GroundTruth& truth, const std::map<int, ObjectModel>& models,
                                             const MatchedResults& results, double threshold_fraction,
                                             const std::string& source) {
  std::vector<RankerSample> samples;
  for (const GtEpisode& episode : truth.episodes) {
    for (const GtFrame& frame : episode.frames) {
      const auto found = results.by_frame.find({episode.scene_id, episode.info.episode_id, frame.im_id});
      if (found == results.by_frame.end()) continue;
      const FrameResult& result = found->second;
      const nlohmann::json* log = RecoveryLog(result);
      if (!log) continue;
      const auto model = models.find(episode.info.obj_id);
      if (model == models.end()) throw InputError("", "models", "a model of obj_id " + std::to_string(episode.info.obj_id));
      if (!log->is_object() || !log->contains("hypotheses") || !log->at("hypotheses").is_array()) {
        Bad(source, result, "hypotheses", "an array");
      }
      for (const nlohmann::json& hypothesis : log->at("hypotheses")) {
        if (!hypothesis.is_object() || !hypothesis.contains("features")) continue;  // diverged: not ranked
        const nlohmann::json& features = hypothesis.at("features");
        RankerSample sample;
        sample.scene_id = episode.scene_id;
        sample.family = episode.family;
        sample.episode_id = episode.info.episode_id;
        sample.im_id = frame.im_id;
        sample.features = {Number(features, "depth_inliers", "features", source, result),
                           Number(features, "free_space", "features", source, result),
                           Number(features, "silhouette", "features", source, result),
                           Number(features, "color", "features", source, result)};
        sample.logged_score = Number(hypothesis, "score", "hypotheses", source, result);
        if (hypothesis.contains("P")) sample.precision = Number(hypothesis, "P", "hypotheses", source, result);
        if (hypothesis.contains("S")) sample.support = Number(hypothesis, "S", "hypotheses", source, result);
        if (hypothesis.contains("source") && hypothesis.at("source").is_string()) {
          sample.source = hypothesis.at("source").get<std::string>();
        }
        sample.accepted = hypothesis.value("accepted", false) == true;
        const std::optional<Rigid3d> refined = ParseLoggedPose(hypothesis.value("refined", nlohmann::json()));
        if (!refined) Bad(source, result, "hypotheses.refined", "6 finite numbers");
        sample.correct = AddSBelow(model->second.points, frame.cam_from_obj, *refined,
                                   threshold_fraction * model->second.diameter);
        samples.push_back(sample);
      }
    }
  }
  return samples;
}

double RocAuc(const std::vector<double>& scores, const std::vector<bool>& labels) {
  std::vector<size_t> order(scores.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] < scores[b]; });
  // Mann-Whitney U: the positives' mean rank among all, ties sharing their mean rank.
  double positive_rank_sum = 0.0;
  size_t positives = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double mean_rank = 0.5 * (i + 1 + j);  // ranks i+1 .. j
    for (size_t k = i; k < j; ++k) {
      if (labels[order[k]]) {
        positive_rank_sum += mean_rank;
        ++positives;
      }
    }
    i = j;
  }
  const size_t negatives = scores.size() - positives;
  if (positives == 0 || negatives == 0) return std::numeric_limits<double>::quiet_NaN();
  return (positive_rank_sum - 0.5 * positives * (positives + 1.0)) / (double(positives) * negatives);
}

}  // namespace rrbench::metrics
