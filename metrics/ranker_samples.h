#pragma once

#include <array>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "metrics/frame_errors.h"
#include "metrics/ground_truth.h"
#include "metrics/results_loading.h"

namespace rrbench::metrics {

/// One ranked pose hypothesis of a tracker's logged recovery work (signals.recovery,
/// docs/episode_format.md) with its ground-truth label.
struct RankerSample {
  int scene_id = 0;
  std::string family;  ///< the scene's family (benchmark.json), for scores per family
  int episode_id = 0;
  int im_id = 0;
  /// The ranker's cues as logged: depth_inliers, free_space, silhouette, color.
  std::array<double, 4> features = {0, 0, 0, 0};
  double logged_score = 0.0;  ///< the score the tracker's ranker gave it
  bool correct = false;       ///< refined pose with ADD-S < threshold_fraction * diameter
  /// The mask agreement logged with it (P, S; NaN when the log has none), where it came from
  /// ("detect", "depth", "offline", ...) and whether the tracker accepted it.
  double precision = std::numeric_limits<double>::quiet_NaN();
  double support = std::numeric_limits<double>::quiet_NaN();
  std::string source;
  bool accepted = false;
};

/// The objects of the episodes whose results hold recovery logs (the models to load).
std::set<int> RankerSampleObjects(const GroundTruth& truth, const MatchedResults& results);

/// Every logged hypothesis that was ranked (not diverged, with features), in the order of the
/// episodes, images and log. `models` must hold RankerSampleObjects. Throws InputError naming
/// `source` for a malformed log.
std::vector<RankerSample> LabelRankerSamples(const GroundTruth& truth, const std::map<int, ObjectModel>& models,
                                             const MatchedResults& results, double threshold_fraction,
                                             const std::string& source);

/// Area under the ROC curve of `scores` for `labels` (the probability that a random positive
/// scores above a random negative, ties counted half); NaN unless both classes occur.
/// Precondition: equal sizes.
double RocAuc(const std::vector<double>& scores, const std::vector<bool>& labels);

}  // namespace rrbench::metrics
