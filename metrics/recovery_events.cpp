#include "metrics/recovery_events.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dataset/core/input_error.h"
#include "dataset/core/statistics.h"

namespace rrbench::metrics {

void EventOptions::Check() const {
  if (window < 1) throw InputError("", "event window", "at least 1 frame");
  if (post_window < 1) throw InputError("", "event post window", "at least 1 frame");
  if (!(success_point_recall >= 0.0 && success_point_recall <= 1.0)) {
    throw InputError("", "event success point recall", "a share in [0, 1]");
  }
}

EventOutcome EvaluateEvent(const GtEvent& event, const std::vector<const FrameErrorRecord*>& episode_records,
                           const EventOptions& options) {
  EventOutcome outcome;
  outcome.scene_id = event.scene_id;
  outcome.event_id = event.info.event_id;
  outcome.episode_id = event.info.episode_id;
  outcome.obj_id = event.info.obj_id;
  outcome.family = event.family;
  outcome.kind = EventKindName(event.info.kind);
  outcome.reappear_image = event.info.reappear_image;
  const int window_end = event.info.reappear_image + options.window;  // exclusive
  for (const FrameErrorRecord* record : episode_records) {
    if (record->im_id < event.info.reappear_image || record->im_id >= window_end) continue;
    if (record->error.adds_point_recall >= options.success_point_recall) {
      outcome.success = true;
      outcome.success_image = record->im_id;
      outcome.delay = record->im_id - event.info.reappear_image;
      break;
    }
  }
  if (!outcome.success) return outcome;
  const int post_end = outcome.success_image + options.post_window;
  double add_sum = 0.0, adds_sum = 0.0;
  for (const FrameErrorRecord* record : episode_records) {
    if (record->im_id < outcome.success_image || record->im_id >= post_end) continue;
    add_sum += record->error.add_point_recall;
    adds_sum += record->error.adds_point_recall;
    ++outcome.post_frames;
  }
  outcome.post_add = add_sum / outcome.post_frames;
  outcome.post_adds = adds_sum / outcome.post_frames;
  return outcome;
}

EventScores SummarizeEvents(const std::vector<EventOutcome>& outcomes) {
  EventScores scores;
  scores.events = static_cast<int>(outcomes.size());
  std::vector<double> delays;
  double add_sum = 0.0, adds_sum = 0.0;
  for (const EventOutcome& outcome : outcomes) {
    add_sum += outcome.post_add;
    adds_sum += outcome.post_adds;
    if (outcome.success) {
      ++scores.successes;
      delays.push_back(outcome.delay);
    }
  }
  if (scores.events > 0) {
    scores.success_rate = 100.0 * scores.successes / scores.events;
    scores.post_add = 100.0 * add_sum / scores.events;
    scores.post_adds = 100.0 * adds_sum / scores.events;
  }
  scores.median_delay = Median(delays);
  return scores;
}

}  // namespace rrbench::metrics
