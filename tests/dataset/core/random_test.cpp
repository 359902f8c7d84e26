#include "dataset/core/random.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

namespace rrbench {
namespace {

TEST_CASE("Rng streams are reproducible and independent", "[random]") {
  Rng a(5), b(5), c(6);
  for (int i = 0; i < 100; ++i) {
    const uint64_t value = a.Next();
    REQUIRE(value == b.Next());
    (void)c;
  }
  CHECK(Rng(5).Next() != Rng(6).Next());
  CHECK(DeriveSeed(5, 0) != DeriveSeed(5, 1));
  CHECK(DeriveSeed(5, 1) == DeriveSeed(5, 1));
}

TEST_CASE("Normal draws have the moments and tails of the standard normal", "[random]") {
  Rng rng(99);
  const int count = 400000;
  double sum = 0.0, sum_squares = 0.0, sum_fourth = 0.0;
  int beyond_two = 0, beyond_three_half = 0;
  for (int i = 0; i < count; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum_squares += x * x;
    sum_fourth += x * x * x * x;
    if (std::abs(x) > 2.0) ++beyond_two;
    if (std::abs(x) > 3.5) ++beyond_three_half;  // past the ziggurat's base layer
  }
  const double mean = sum / count, variance = sum_squares / count - mean * mean;
  CHECK(std::abs(mean) < 0.01);
  CHECK(variance == Approx(1.0).epsilon(0.01));
  CHECK(sum_fourth / count == Approx(3.0).epsilon(0.03));
  CHECK(beyond_two / double(count) == Approx(0.0455).epsilon(0.05));
  CHECK(beyond_three_half / double(count) == Approx(4.65e-4).epsilon(0.25));
}

TEST_CASE("Uniform integers cover their range evenly", "[random]") {
  Rng rng(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[rng.UniformInt(0, 6)];
  for (int count : counts) CHECK(std::abs(count - 10000) < 500);
}

}  // namespace
}  // namespace rrbench
