#pragma once

#include <string>
#include <vector>

#include "metrics/frame_errors.h"

namespace rrbench::metrics {

/// The paper's event-level recovery protocol (Experiments, Metrics; Table IV). Windows count
/// images by id: the success window is images reappear_image .. reappear_image + window - 1 (the
/// reappearance image is offset 0); the post-recovery window is images s .. s + post_window - 1
/// from the first successful image s. Images of a window without a record (beyond the episode,
/// or no ground truth) are skipped; visibility does not matter inside a window.
struct EventOptions {
  int window = 10;                     ///< frames after reappearance searched for a success
  int post_window = 10;                ///< frames averaged from the first success
  double success_point_recall = 0.9;   ///< success: ADD-S point-level AR >= this (share, 0..1)
  void Check() const;                  ///< throws InputError unless windows >= 1, recall in [0, 1]
};

/// The outcome of one lost-reappear event for one method.
struct EventOutcome {
  int scene_id = 0;
  int event_id = 0;
  int episode_id = 0;
  int obj_id = 0;
  std::string family;
  std::string kind;         ///< EventKindName
  int reappear_image = 0;
  bool success = false;
  int success_image = -1;   ///< first image of the window meeting the success rule, -1 if none
  int delay = -1;           ///< success_image - reappear_image (0: recovered on reappearance)
  double post_add = 0.0;    ///< mean ADD point-level AR (0..1) over the post window, 0 if failed
  double post_adds = 0.0;   ///< same for ADD-S
  int post_frames = 0;      ///< records averaged
};

/// One event. `episode_records` are the method's records of the event's episode, ascending im_id.
EventOutcome EvaluateEvent(const GtEvent& event, const std::vector<const FrameErrorRecord*>& episode_records,
                           const EventOptions& options);

/// Pooled over a set of events. Percentages like every rrbench score (Table IV prints them as
/// fractions: divide by 100).
struct EventScores {
  int events = 0;
  int successes = 0;
  double success_rate = 0.0;  ///< percent of events recovered
  double post_add = 0.0;      ///< percent: mean of post_add over all events (failures count 0)
  double post_adds = 0.0;     ///< percent
  double median_delay = 0.0;  ///< frames, median over successes (mean of the middle two); NaN if none
};
EventScores SummarizeEvents(const std::vector<EventOutcome>& outcomes);

}  // namespace rrbench::metrics
