#include "dataset/core/statistics.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "dataset/core/random.h"

namespace rrbench {
namespace {

TEST_CASE("Median of an odd, even and empty list", "[statistics]") {
  CHECK(Median({3.0, 1.0, 2.0}) == 2.0);
  CHECK(Median({9.0, 1.0}) == 5.0);
  CHECK(Median({4.0, 1.0, 3.0, 2.0}) == 2.5);
  CHECK(std::isnan(Median({})));
  CHECK(Median({}, 0.0) == 0.0);
  CHECK(Median({7.0}, 0.0) == 7.0);
}

TEST_CASE("Median splits a random list in half", "[statistics]") {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> values(1 + trial);
    for (double& value : values) value = rng.Uniform(-10, 10);
    const double median = Median(values);
    int below = 0, above = 0;
    for (double value : values) {
      below += value < median;
      above += value > median;
    }
    CHECK(below <= static_cast<int>(values.size()) / 2);
    CHECK(above <= static_cast<int>(values.size()) / 2);
  }
}

}  // namespace
}  // namespace rrbench
