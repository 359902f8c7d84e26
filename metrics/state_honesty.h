#pragma once

#include <vector>

#include "metrics/frame_errors.h"

namespace rrbench::metrics {

/// Whether the tracker claimed a usable pose in a record: it gave a pose and its state is not a
/// lost one ("lost", "recovering"). A record without a state (BOP CSV, FoundationPose folders)
/// with a pose is confident: such a method never says it is lost.
bool SaysConfident(const FrameErrorRecord& record);

/// Does the tracker know when it is wrong (docs/metrics.md, "State honesty")? Each episode
/// image falls in one cell of ground truth (visible with visib_fract >= visib_threshold and
/// correct at ADD-S < threshold * d; visible and wrong; absent) x what the tracker said
/// (confident or lost, SaysConfident). Rates are percentages, NaN when their denominator is 0.
struct StateHonesty {
  int frames = 0;
  int correct_confident = 0;
  int correct_lost = 0;
  int wrong_confident = 0;
  int wrong_lost = 0;
  int absent_confident = 0;
  int absent_lost = 0;
  double silent_failure_rate = 0.0;  ///< wrong_confident / (wrong_confident + wrong_lost)
  double ghost_rate = 0.0;           ///< absent_confident / (absent_confident + absent_lost)
  double false_loss_rate = 0.0;      ///< correct_lost / (correct_confident + correct_lost)
  /// Bad stretches: maximal runs of consecutive episode images that are absent or wrong.
  int stretches = 0;
  int detected_stretches = 0;  ///< stretches holding at least one lost image
  /// Frames from a stretch's first image to its first lost image (0: lost on the first image),
  /// median over the detected stretches (mean of the two middle values); NaN when none.
  double median_detection_delay = 0.0;
};

/// Scores `episodes` (each one episode's records, ascending im_id) pooled. `visib_threshold`
/// (share) and `threshold_fraction` (of the diameter) as ScoreOptions.
StateHonesty ScoreStateHonesty(const std::vector<std::vector<const FrameErrorRecord*>>& episodes,
                               double visib_threshold, double threshold_fraction);

/// The equal-weight mean over `families` of each rate and of the median delay (over the
/// families where it is defined); counts are summed.
StateHonesty MeanStateHonesty(const std::vector<StateHonesty>& families);

}  // namespace rrbench::metrics
