#include "metrics/ranker_samples.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench::metrics {
namespace {

TEST_CASE("RocAuc: hand-computed values, ties, and the pairwise definition", "[ranker_samples]") {
  // Positives 0.35 and 0.8 against negatives 0.1 and 0.4: 3 of 4 pairs ordered.
  CHECK(RocAuc({0.1, 0.4, 0.35, 0.8}, {false, false, true, true}) == Approx(0.75));
  CHECK(RocAuc({0.5, 0.5}, {true, false}) == Approx(0.5));
  CHECK(std::isnan(RocAuc({0.1, 0.2}, {true, true})));
  Rng rng(5);
  std::vector<double> scores;
  std::vector<bool> labels;
  for (int i = 0; i < 200; ++i) {
    scores.push_back(std::round(rng.Uniform(0.0, 10.0)));  // many ties
    labels.push_back(rng.Uniform(0.0, 1.0) < 0.3 + 0.04 * scores.back());
  }
  double pairs = 0.0, ordered = 0.0;
  for (size_t i = 0; i < scores.size(); ++i) {
    for (size_t j = 0; j < scores.size(); ++j) {
      if (!labels[i] || labels[j]) continue;
      pairs += 1.0;
      ordered += scores[i] > scores[j] ? 1.0 : scores[i] == scores[j] ? 0.5 : 0.0;
    }
  }
  CHECK(RocAuc(scores, labels) == Approx(ordered / pairs));
}

TEST_CASE("LabelRankerSamples labels each ranked logged hypothesis by its refined pose", "[ranker_samples]") {
  std::vector<Eigen::Vector3d> points;
  for (int i = -2; i <= 2; ++i) points.emplace_back(0.02 * i, 0.01 * i * i, 0.0);
  const std::map<int, ObjectModel> models = {{1, ObjectModelFromMetres(points, 1.0)}};
  GroundTruth truth;
  truth.families = {"alpha"};
  GtEpisode episode;
  episode.scene_id = 3;
  episode.family = "alpha";
  episode.info.obj_id = 1;
  const Rigid3d gt(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1));
  episode.frames = {GtFrame{0, gt, 1.0}, GtFrame{1, gt, 0.0}};
  truth.episodes = {episode};
  const auto hypothesis = [](double dx, bool diverged) {
    nlohmann::json entry = {{"initial", {0, 0, 0, 0, 0, 1}}, {"refined", {0, 0, 0, dx, 0, 1}}, {"diverged", diverged}};
    if (!diverged) {
      entry["score"] = 0.3;
      entry["features"] = {{"depth_inliers", 0.9}, {"free_space", 0.0}, {"silhouette", 0.7}, {"color", 0.1}};
    }
    return entry;
  };
  MatchedResults results;
  FrameResult result;
  result.scene_id = 3;
  result.obj_id = 1;
  result.im_id = 1;
  result.signals["recovery"] = {{"regions", nlohmann::json::array()},
                                {"hypotheses", {hypothesis(0.05, false), hypothesis(0.0, true), hypothesis(0.3, false)}}};
  results.by_frame[{3, 0, 1}] = result;
  CHECK(RankerSampleObjects(truth, results) == std::set<int>{1});
  const std::vector<RankerSample> samples = LabelRankerSamples(truth, models, results, 0.1, "r.jsonl");
  REQUIRE(samples.size() == 2);  // the diverged one was not ranked
  CHECK(samples[0].correct);
  CHECK_FALSE(samples[1].correct);
  CHECK(samples[0].features[0] == 0.9);
  CHECK(samples[0].features[2] == 0.7);
  CHECK(samples[0].logged_score == 0.3);
  CHECK(samples[0].scene_id == 3);
  CHECK(samples[0].im_id == 1);
  results.by_frame[{3, 0, 1}].signals["recovery"]["hypotheses"][0]["features"].erase("color");
  CHECK_THROWS_AS(LabelRankerSamples(truth, models, results, 0.1, "r.jsonl"), InputError);
}

}  // namespace
}  // namespace rrbench::metrics
