#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "dataset/core/shard.h"

namespace rrbench {
namespace {

TEST_CASE("ParseShard reads K/N and refuses everything else", "[shard]") {
  const Shard shard = ParseShard("2/3");
  CHECK(shard.index == 2);
  CHECK(shard.count == 3);
  CHECK(shard.ToString() == "2/3");
  CHECK(ParseShard("0/1").whole());
  for (const char* bad : {"3/3", "1", "1-2", "a/b", "-1/2", "1/0", "/2", "1/", "1/2/3", " 1/2", "0/1000000"}) {
    INFO(bad);
    CHECK_THROWS_AS(ParseShard(bad), InputError);
  }
  CHECK_THROWS_WITH(ParseShard("3/3", "cmd"), Catch::Contains("--shard") && Catch::Contains("K/N"));
}

TEST_CASE("AssignShards partitions every unit, deterministically and balanced", "[shard]") {
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int units = 1 + static_cast<int>(rng.Uniform(0.0, 40.0));
    std::vector<double> costs;
    for (int u = 0; u < units; ++u) costs.push_back(rng.Uniform(1.0, 100.0));
    for (int count = 1; count <= 5; ++count) {
      const std::vector<int> shard_of = AssignShards(costs, count);
      REQUIRE(shard_of.size() == costs.size());
      CHECK(shard_of == AssignShards(costs, count));
      std::vector<double> load(count, 0.0);
      double largest = 0.0, total = 0.0;
      for (int u = 0; u < units; ++u) {
        REQUIRE(shard_of[u] >= 0);
        REQUIRE(shard_of[u] < count);
        load[shard_of[u]] += costs[u];
        largest = std::max(largest, costs[u]);
        total += costs[u];
      }
      // Greedy longest-first: no shard exceeds the mean load by more than the largest unit.
      for (double l : load) CHECK(l <= total / count + largest + 1e-9);
    }
  }
  // Equal costs fall round-robin in index order.
  CHECK(AssignShards({1, 1, 1, 1, 1}, 2) == std::vector<int>{0, 1, 0, 1, 0});
  CHECK(AssignShards({5, 1, 9}, 2) == std::vector<int>{1, 1, 0});
}

}  // namespace
}  // namespace rrbench
