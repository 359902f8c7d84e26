#include "metrics/state_honesty.h"

#include <cmath>
#include <limits>

#include "dataset/core/statistics.h"
#include "metrics/recovery_events.h"

namespace rrbench::metrics {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

double Percent(int count, int total) { return total > 0 ? 100.0 * count / total : kNaN; }

}  // namespace

bool SaysConfident(const FrameErrorRecord& record) {
  return record.has_estimate && record.state != "lost" && record.state != "recovering";
}

StateHonesty ScoreStateHonesty(const std::vector<std::vector<const FrameErrorRecord*>>& episodes,
                               double visib_threshold, double threshold_fraction) {
  StateHonesty honesty;
  std::vector<double> delays;
  for (const std::vector<const FrameErrorRecord*>& episode : episodes) {
    int stretch_start = -1;    // index of the current bad stretch's first image, -1 outside one
    bool stretch_detected = false;
    for (size_t i = 0; i < episode.size(); ++i) {
      const FrameErrorRecord& record = *episode[i];
      const bool confident = SaysConfident(record);
      const bool visible = record.visib_fract >= visib_threshold;
      const bool correct = visible && record.error.adds < threshold_fraction * record.diameter_mm;
      ++honesty.frames;
      if (!visible) {
        ++(confident ? honesty.absent_confident : honesty.absent_lost);
      } else if (correct) {
        ++(confident ? honesty.correct_confident : honesty.correct_lost);
      } else {
        ++(confident ? honesty.wrong_confident : honesty.wrong_lost);
      }
      if (correct) {
        stretch_start = -1;
        continue;
      }
      if (stretch_start < 0) {
        stretch_start = static_cast<int>(i);
        stretch_detected = false;
        ++honesty.stretches;
      }
      if (!confident && !stretch_detected) {
        stretch_detected = true;
        ++honesty.detected_stretches;
        delays.push_back(static_cast<double>(static_cast<int>(i) - stretch_start));
      }
    }
  }
  honesty.silent_failure_rate = Percent(honesty.wrong_confident, honesty.wrong_confident + honesty.wrong_lost);
  honesty.ghost_rate = Percent(honesty.absent_confident, honesty.absent_confident + honesty.absent_lost);
  honesty.false_loss_rate = Percent(honesty.correct_lost, honesty.correct_confident + honesty.correct_lost);
  honesty.median_detection_delay = Median(delays);
  return honesty;
}

StateHonesty MeanStateHonesty(const std::vector<StateHonesty>& families) {
  StateHonesty mean;
  double* const rates[] = {&mean.silent_failure_rate, &mean.ghost_rate, &mean.false_loss_rate,
                           &mean.median_detection_delay};
  double sums[4] = {0, 0, 0, 0};
  int counts[4] = {0, 0, 0, 0};
  for (const StateHonesty& family : families) {
    mean.frames += family.frames;
    mean.correct_confident += family.correct_confident;
    mean.correct_lost += family.correct_lost;
    mean.wrong_confident += family.wrong_confident;
    mean.wrong_lost += family.wrong_lost;
    mean.absent_confident += family.absent_confident;
    mean.absent_lost += family.absent_lost;
    mean.stretches += family.stretches;
    mean.detected_stretches += family.detected_stretches;
    const double values[] = {family.silent_failure_rate, family.ghost_rate, family.false_loss_rate,
                             family.median_detection_delay};
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(values[k])) continue;
      sums[k] += values[k];
      ++counts[k];
    }
  }
  for (int k = 0; k < 4; ++k) *rates[k] = counts[k] > 0 ? sums[k] / counts[k] : kNaN;
  return mean;
}

}  // namespace rrbench::metrics
