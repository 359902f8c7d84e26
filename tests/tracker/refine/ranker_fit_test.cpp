#include "tracker/refine/ranker_fit.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench {
namespace {

TEST_CASE("FitRanker recovers the weights that generated the labels", "[ranker_fit]") {
  // Labels drawn from a known logistic model of the four cues.
  RankerOptions truth;
  truth.bias = -3.0;
  truth.weight_inliers = 5.0;
  truth.weight_free_space = -4.0;
  truth.weight_silhouette = 2.0;
  truth.weight_color = 0.0;
  Rng rng(3);
  std::vector<std::array<double, 4>> features;
  std::vector<bool> correct;
  for (int i = 0; i < 4000; ++i) {
    const std::array<double, 4> f = {rng.Uniform(0.0, 1.0), rng.Uniform(0.0, 1.0), rng.Uniform(0.0, 1.0),
                                     rng.Uniform(-1.0, 1.0)};
    features.push_back(f);
    correct.push_back(rng.Uniform(0.0, 1.0) < RankerScore(truth, f));
  }
  RankerFitOptions options;
  options.regularization = 0.0;
  const RankerOptions fitted = FitRanker(features, correct, RankerOptions{}, options);
  CHECK(fitted.bias == Approx(truth.bias).margin(0.8));
  CHECK(fitted.weight_inliers == Approx(truth.weight_inliers).margin(1.0));
  CHECK(fitted.weight_free_space == Approx(truth.weight_free_space).margin(1.0));
  CHECK(fitted.weight_silhouette == Approx(truth.weight_silhouette).margin(0.8));
  CHECK(std::abs(fitted.weight_color) < 0.5);
  CHECK(fitted.inlier_fraction_of_diameter == RankerOptions{}.inlier_fraction_of_diameter);
}

TEST_CASE("FitRanker needs correct and wrong hypotheses", "[ranker_fit]") {
  CHECK_THROWS_AS(FitRanker({{0.5, 0.0, 0.5, 0.0}}, {true}, RankerOptions{}), InputError);
  CHECK_THROWS_AS(FitRanker({}, {}, RankerOptions{}), InputError);
}

TEST_CASE("RankerScore is the Ranker's logistic score", "[ranker_fit]") {
  const RankerOptions defaults;
  const std::array<double, 4> f = {0.8, 0.1, 0.6, 0.2};
  const double logit = defaults.bias + defaults.weight_inliers * 0.8 + defaults.weight_free_space * 0.1 +
                       defaults.weight_silhouette * 0.6 + defaults.weight_color * 0.2;
  CHECK(RankerScore(defaults, f) == Approx(1.0 / (1.0 + std::exp(-logit))));
}

}  // namespace
}  // namespace rrbench
