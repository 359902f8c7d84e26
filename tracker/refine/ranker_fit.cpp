#include "tracker/refine/ranker_fit.h"

#include <cmath>
#include <opencv2/ml.hpp>

#include "dataset/core/input_error.h"

namespace rrbench {

void RankerFitOptions::Check(const std::string& source) const {
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) throw InputError(source, "learning_rate", "> 0");
  if (iterations < 1) throw InputError(source, "iterations", "at least 1");
  if (!(regularization >= 0.0) || !std::isfinite(regularization)) throw InputError(source, "regularization", ">= 0");
}

RankerOptions FitRanker(const std::vector<std::array<double, 4>>& features, const std::vector<bool>& correct,
                        const RankerOptions& base, const RankerFitOptions& options) {
  options.Check();
  size_t positives = 0;
  for (bool label : correct) positives += label;
  if (features.size() != correct.size() || positives == 0 || positives == correct.size()) {
    throw InputError("ranker fit", "samples", "correct and wrong hypotheses (got " + std::to_string(positives) +
                                                  " correct of " + std::to_string(correct.size()) + ")");
  }
  cv::Mat samples(static_cast<int>(features.size()), 4, CV_32F), labels(static_cast<int>(features.size()), 1, CV_32F);
  for (size_t i = 0; i < features.size(); ++i) {
    for (int k = 0; k < 4; ++k) samples.at<float>(static_cast<int>(i), k) = static_cast<float>(features[i][k]);
    labels.at<float>(static_cast<int>(i), 0) = correct[i] ? 1.0f : 0.0f;
  }
  cv::Ptr<cv::ml::LogisticRegression> model = cv::ml::LogisticRegression::create();
  // OpenCV's batch step is alpha / m times the gradient, which it already averages over the m
  // samples: alpha = learning_rate * m makes the step learning_rate times the mean gradient.
  model->setLearningRate(options.learning_rate * static_cast<double>(features.size()));
  model->setIterations(options.iterations);
  model->setRegularization(options.regularization > 0.0 ? cv::ml::LogisticRegression::REG_L2
                                                        : cv::ml::LogisticRegression::REG_DISABLE);
  model->setTrainMethod(cv::ml::LogisticRegression::BATCH);
  model->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, options.iterations, 0.0));
  if (!model->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, labels))) {
    throw InputError("ranker fit", "samples", "data cv::ml::LogisticRegression can fit");
  }
  // One row for two classes: the intercept, then one weight per cue; it gives the probability of
  // the larger label (1, correct).
  const cv::Mat thetas = model->get_learnt_thetas();
  if (thetas.rows != 1 || thetas.cols != 5) throw InputError("ranker fit", "thetas", "1 x 5 learnt parameters");
  cv::Mat theta;
  thetas.convertTo(theta, CV_64F);
  RankerOptions fitted = base;
  fitted.bias = theta.at<double>(0, 0);
  fitted.weight_inliers = theta.at<double>(0, 1);
  fitted.weight_free_space = theta.at<double>(0, 2);
  fitted.weight_silhouette = theta.at<double>(0, 3);
  fitted.weight_color = theta.at<double>(0, 4);
  fitted.Check("ranker fit");
  return fitted;
}

}  // namespace rrbench
