#include "metrics/aggregation.h"

#include <cmath>
#include <limits>

#include "dataset/core/input_error.h"

namespace rrbench::metrics {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Evaluated(const FrameErrorRecord& record, const ScoreOptions& options) {
  return record.visib_fract >= options.visib_threshold;
}

}  // namespace

void ScoreOptions::Check() const {
  if (!(visib_threshold >= 0.0 && visib_threshold <= 1.0)) throw InputError("", "visib threshold", "a share in [0, 1]");
  if (!(threshold_fraction > 0.0) || !std::isfinite(threshold_fraction)) {
    throw InputError("", "threshold fraction", "a finite share of the diameter > 0");
  }
  if (!(absolute_threshold > 0.0) || !std::isfinite(absolute_threshold)) {
    throw InputError("", "absolute threshold", "a finite distance > 0 in metres");
  }
  events.Check();
}

AccuracyScores ScoreFrames(const std::vector<const FrameErrorRecord*>& frames, const ScoreOptions& options) {
  AccuracyScores scores;
  scores.frames = static_cast<int>(frames.size());
  std::vector<double> add, adds, add_mm, adds_mm;
  for (const FrameErrorRecord* record : frames) {
    if (!record->has_estimate) ++scores.missing;
    // Millimetres over millimetres: an error of exactly 0.1 d in the files is exactly the
    // threshold here too (the division is correctly rounded), so `<` leaves it out as BOP does.
    add.push_back(record->error.add / record->diameter_mm);
    adds.push_back(record->error.adds / record->diameter_mm);
    add_mm.push_back(record->error.add);
    adds_mm.push_back(record->error.adds);
  }
  const double absolute_threshold_mm = 1000.0 * options.absolute_threshold;
  scores.add_auc = Auc(add, options.threshold_fraction, options.auc_method);
  scores.adds_auc = Auc(adds, options.threshold_fraction, options.auc_method);
  scores.add_ar = RecallAt(add, options.threshold_fraction);
  scores.adds_ar = RecallAt(adds, options.threshold_fraction);
  scores.add_auc_absolute = Auc(add_mm, absolute_threshold_mm, options.auc_method);
  scores.adds_auc_absolute = Auc(adds_mm, absolute_threshold_mm, options.auc_method);
  scores.add_auc_ycbv = Auc(add_mm, 1000.0 * kYcbvAucThresholdM, AucMethod::kVocap);
  scores.adds_auc_ycbv = Auc(adds_mm, 1000.0 * kYcbvAucThresholdM, AucMethod::kVocap);
  return scores;
}

FpsScore ScoreFps(const std::vector<const FrameErrorRecord*>& records) {
  FpsScore score;
  for (const FrameErrorRecord* record : records) {
    if (record->time_s < 0.0) continue;
    ++score.frames;
    score.seconds += record->time_s;
  }
  score.fps = score.frames > 0 && score.seconds > 0.0 ? score.frames / score.seconds : kNaN;
  return score;
}

MethodScores ComputeScores(const std::string& method, const std::vector<FrameErrorRecord>& records,
                           const std::vector<std::string>& families, const std::map<int, ObjectInfo>& objects,
                           const std::vector<GtEvent>& events, const ScoreOptions& options) {
  options.Check();
  MethodScores scores;
  scores.method = method;
  scores.options = options;
  scores.families = families;
  for (const auto& [obj_id, info] : objects) {
    scores.object_names[obj_id] = info.name;
    scores.object_families[obj_id] = info.family;
  }
  std::map<int, std::vector<const FrameErrorRecord*>> by_object;
  std::map<std::string, std::vector<const FrameErrorRecord*>> by_family, all_by_family;
  std::map<std::pair<int, int>, std::vector<const FrameErrorRecord*>> by_episode;
  for (const FrameErrorRecord& record : records) {
    all_by_family[record.family].push_back(&record);
    by_episode[{record.scene_id, record.episode_id}].push_back(&record);
    if (!Evaluated(record, options)) continue;
    by_object[record.obj_id].push_back(&record);
    by_family[record.family].push_back(&record);
  }
  for (const auto& [obj_id, frames] : by_object) scores.objects[obj_id] = ScoreFrames(frames, options);

  int scored_families = 0, timed_families = 0;
  double fps_sum = 0.0;
  for (const std::string& family : families) {
    const auto frames = by_family.find(family);
    if (frames != by_family.end()) {
      const AccuracyScores family_scores = ScoreFrames(frames->second, options);
      scores.family_scores[family] = family_scores;
      ++scored_families;
      scores.mean.frames += family_scores.frames;
      scores.mean.missing += family_scores.missing;
      scores.mean.add_auc += family_scores.add_auc;
      scores.mean.add_ar += family_scores.add_ar;
      scores.mean.adds_auc += family_scores.adds_auc;
      scores.mean.adds_ar += family_scores.adds_ar;
      scores.mean.add_auc_absolute += family_scores.add_auc_absolute;
      scores.mean.adds_auc_absolute += family_scores.adds_auc_absolute;
      scores.mean.add_auc_ycbv += family_scores.add_auc_ycbv;
      scores.mean.adds_auc_ycbv += family_scores.adds_auc_ycbv;
    }
    const auto all = all_by_family.find(family);
    if (all != all_by_family.end()) {
      const FpsScore fps = ScoreFps(all->second);
      scores.family_fps[family] = fps;
      if (std::isfinite(fps.fps)) {
        ++timed_families;
        fps_sum += fps.fps;
      }
    }
  }
  if (scored_families > 0) {
    for (double* value : {&scores.mean.add_auc, &scores.mean.add_ar, &scores.mean.adds_auc, &scores.mean.adds_ar,
                          &scores.mean.add_auc_absolute, &scores.mean.adds_auc_absolute, &scores.mean.add_auc_ycbv,
                          &scores.mean.adds_auc_ycbv}) {
      *value /= scored_families;
    }
  }
  scores.mean_fps = timed_families > 0 ? fps_sum / timed_families : kNaN;

  std::map<std::string, std::vector<std::vector<const FrameErrorRecord*>>> episodes_by_family;
  for (const auto& [key, episode] : by_episode) episodes_by_family[episode.front()->family].push_back(episode);
  std::vector<StateHonesty> honesty;
  for (const std::string& family : families) {
    const auto episodes = episodes_by_family.find(family);
    if (episodes == episodes_by_family.end()) continue;
    scores.family_honesty[family] =
        ScoreStateHonesty(episodes->second, options.visib_threshold, options.threshold_fraction);
    honesty.push_back(scores.family_honesty[family]);
  }
  scores.mean_honesty = MeanStateHonesty(honesty);

  static const std::vector<const FrameErrorRecord*> kNoRecords;
  std::map<std::string, std::vector<EventOutcome>> by_event_family, by_kind;
  for (const GtEvent& event : events) {
    const auto episode = by_episode.find({event.scene_id, event.info.episode_id});
    const EventOutcome outcome =
        EvaluateEvent(event, episode == by_episode.end() ? kNoRecords : episode->second, options.events);
    scores.event_outcomes.push_back(outcome);
    by_event_family[outcome.family].push_back(outcome);
    by_kind[outcome.kind].push_back(outcome);
  }
  scores.events = SummarizeEvents(scores.event_outcomes);
  for (const auto& [family, outcomes] : by_event_family) scores.family_events[family] = SummarizeEvents(outcomes);
  for (const auto& [kind, outcomes] : by_kind) scores.kind_events[kind] = SummarizeEvents(outcomes);
  return scores;
}

}  // namespace rrbench::metrics
