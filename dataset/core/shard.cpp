#include "dataset/core/shard.h"

#include <algorithm>
#include <numeric>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

constexpr int kMaxShards = 100000;
const char* const kExpectation = "K/N with 0 <= K < N <= 100000, e.g. 0/4 (K counts from 0)";

bool ParseCount(const std::string& digits, int& value) {
  if (digits.empty() || digits.size() > 6) return false;
  value = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + (c - '0');
  }
  return true;
}

}  // namespace

std::string Shard::ToString() const { return std::to_string(index) + "/" + std::to_string(count); }

void Shard::Check() const {
  if (count < 1 || count > kMaxShards || index < 0 || index >= count) {
    throw InputError("", "--shard", std::string(kExpectation) + " (got " + ToString() + ")");
  }
}

Shard ParseShard(const std::string& text, const std::string& where) {
  const size_t slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos || !ParseCount(text.substr(0, slash), shard.index) ||
      !ParseCount(text.substr(slash + 1), shard.count) || shard.count < 1 || shard.count > kMaxShards ||
      shard.index >= shard.count) {
    throw InputError(where, "--shard", std::string(kExpectation) + " (got '" + text + "')");
  }
  return shard;
}

std::vector<int> AssignShards(const std::vector<double>& costs, int count) {
  std::vector<int> shard_of(costs.size(), 0);
  if (count <= 1) return shard_of;
  std::vector<size_t> order(costs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return costs[a] > costs[b]; });
  std::vector<double> load(static_cast<size_t>(count), 0.0);
  for (size_t unit : order) {
    const int lightest = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    shard_of[unit] = lightest;
    load[static_cast<size_t>(lightest)] += costs[unit];
  }
  return shard_of;
}

std::vector<size_t> UnitsOfShard(const std::vector<double>& costs, const Shard& shard) {
  shard.Check();
  const std::vector<int> shard_of = AssignShards(costs, shard.count);
  std::vector<size_t> mine;
  for (size_t i = 0; i < shard_of.size(); ++i) {
    if (shard_of[i] == shard.index) mine.push_back(i);
  }
  return mine;
}

}  // namespace rrbench
