#include "metrics/auc.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench::metrics {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

std::vector<double> RandomErrors(Rng& rng, int count) {
  std::vector<double> errors;
  for (int i = 0; i < count; ++i) {
    const double u = rng.Uniform();
    if (u < 0.1) errors.push_back(kInf);                        // no estimate
    else if (u < 0.15) errors.push_back(0.0);                   // exact
    else if (u < 0.2) errors.push_back(0.1);                    // exactly the threshold
    else if (u < 0.25) errors.push_back(0.05);                  // ties
    else errors.push_back(rng.Uniform(0.0, 0.2));
  }
  return errors;
}

TEST_CASE("Hand-computed AUC and AR of four frames", "[auc]") {
  // tau = 0.1, errors 0.02, 0.05, 0.1, inf (tests/data/metrics/README.md, case A).
  const std::vector<double> errors = {0.02, 0.05, 0.1, kInf};
  // AR: 0.02 and 0.05 are below 0.1; 0.1 is not (strict): 2 / 4.
  REQUIRE(RecallAt(errors, 0.1) == Approx(50.0));
  // Exact: mean of 0.8, 0.5, 0, 0 = 0.325.
  REQUIRE(AucExact(errors, 0.1) == Approx(32.5));
  // VOCap: segments [0,0.02]*1/4 + [0.02,0.05]*2/4 + [0.05,0.1]*3/4 + [0.1,0.1]*3/4, *10
  //      = (0.005 + 0.015 + 0.0375) * 10 = 0.575.
  REQUIRE(AucVocap(errors, 0.1) == Approx(57.5));
  // Trapezoid101 at t_k = 0.001 k: recall 0 for k <= 20, 25% for k = 21..50, 50% for
  // k = 51..100. Sum of r_k = 30*25 + 50*50 = 3250, minus (r_0 + r_100)/2 = 25, / 100 = 32.25.
  REQUIRE(AucTrapezoid101(errors, 0.1) == Approx(32.25));
  REQUIRE(AucExact({}, 0.1) == 0.0);
  REQUIRE(AucVocap({}, 0.1) == 0.0);
  REQUIRE(RecallAt({}, 0.1) == 0.0);
}

TEST_CASE("The exact area equals numeric integration of the recall curve", "[auc]") {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<double> errors = RandomErrors(rng, 50 + 20 * trial);
    const double tau = 0.1;
    const int steps = 20000;
    // Recall is non-decreasing, so the left and right Riemann sums bracket the integral.
    double left = 0.0, right = 0.0;
    for (int k = 0; k < steps; ++k) {
      left += RecallAt(errors, tau * k / steps);
      right += RecallAt(errors, tau * (k + 1) / steps);
    }
    left /= steps;
    right /= steps;
    const double exact = AucExact(errors, tau);
    REQUIRE(left <= exact + 1e-9);
    REQUIRE(exact <= right + 1e-9);
    REQUIRE(right - left <= 100.0 / steps + 1e-9);
  }
}

TEST_CASE("The AUC variants agree on their documented relations", "[auc]") {
  Rng rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<double> errors = RandomErrors(rng, 1 + trial);
    const double tau = 0.1;
    const double exact = AucExact(errors, tau);
    const double vocap = AucVocap(errors, tau);
    const double trapezoid = AucTrapezoid101(errors, tau);
    // VOCap uses each step's right-hand accuracy: it exceeds the exact area by exactly
    // (largest error kept, i.e. <= tau) / (n tau).
    double largest_kept = 0.0;
    for (double e : errors) {
      if (e <= tau) largest_kept = std::max(largest_kept, e);
    }
    REQUIRE(vocap - exact == Approx(100.0 * largest_kept / (errors.size() * tau)).margin(1e-9));
    REQUIRE(vocap - exact <= 100.0 / errors.size() + 1e-9);
    // The trapezoid rule on a monotone curve is within half a step times the rise.
    REQUIRE(std::abs(trapezoid - exact) <= RecallAt(errors, tau) / 200.0 + 1e-9);
    // All are areas of a curve bounded by its final value.
    for (double auc : {exact, vocap, trapezoid}) {
      REQUIRE(auc >= 0.0);
      REQUIRE(auc <= 100.0 + 1e-9);
    }
    REQUIRE(exact <= RecallAt(errors, tau) + 1e-9);
  }
}

TEST_CASE("AUC of perfect and of absent estimates", "[auc]") {
  const std::vector<double> perfect(10, 0.0), absent(10, kInf);
  for (AucMethod method : {AucMethod::kExact, AucMethod::kVocap, AucMethod::kTrapezoid101}) {
    REQUIRE(Auc(absent, 0.1, method) == 0.0);
  }
  REQUIRE(Auc(perfect, 0.1, AucMethod::kExact) == Approx(100.0));
  REQUIRE(Auc(perfect, 0.1, AucMethod::kVocap) == Approx(100.0));
  // Recall at t = 0 is 0 (nothing is strictly below 0), so the first trapezoid is half empty.
  REQUIRE(Auc(perfect, 0.1, AucMethod::kTrapezoid101) == Approx(99.5));
  REQUIRE(RecallAt(perfect, 0.1) == 100.0);
}

TEST_CASE("AUC method names round-trip and unknown names are an input error", "[auc]") {
  for (AucMethod method : {AucMethod::kExact, AucMethod::kVocap, AucMethod::kTrapezoid101}) {
    REQUIRE(ParseAucMethod(AucMethodName(method), "--auc") == method);
  }
  REQUIRE_THROWS_AS(ParseAucMethod("simpson", "--auc"), InputError);
}

TEST_CASE("The recall curve starts at zero and ends at the recall just below the threshold", "[auc]") {
  const std::vector<double> curve = RecallCurve({0.02, 0.05, 0.1, kInf}, 0.1, 11);
  REQUIRE(curve.size() == 11);
  REQUIRE(curve.front() == 0.0);
  REQUIRE(curve[3] == Approx(25.0));  // t = 0.03
  REQUIRE(curve.back() == Approx(50.0));
}

}  // namespace
}  // namespace rrbench::metrics
