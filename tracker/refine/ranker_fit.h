#pragma once

#include <array>
#include <string>
#include <vector>

#include "tracker/refine/ranker.h"

namespace rrbench {

/// Parameters of the ranker's logistic fit (OpenCV's cv::ml::LogisticRegression, batch
/// gradient descent with L2 regularisation).
struct RankerFitOptions {
  double learning_rate = 0.5;    ///< step per iteration, times the mean gradient
  int iterations = 5000;
  double regularization = 1e-3;  ///< L2 weight (OpenCV scales it by the sample count)
  void Check(const std::string& source = "ranker fit") const;
};

/// Fits the Ranker's bias and cue weights to `features` (depth_inliers, free_space,
/// silhouette, color per hypothesis, as RankScore holds them) and `correct` labels; the other
/// fields of `base` are kept. Throws InputError unless both classes occur.
RankerOptions FitRanker(const std::vector<std::array<double, 4>>& features, const std::vector<bool>& correct,
                        const RankerOptions& base, const RankerFitOptions& options = {});


}  // namespace rrbench
