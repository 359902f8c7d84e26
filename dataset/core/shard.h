#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rrbench {

/// One part of a run split over N processes (`--shard K/N`): this process does the work units
/// assigned to shard `index` of `count`. The default, 0/1, is the whole run.
struct Shard {
  int index = 0;  ///< K, 0 <= K < count (0-based, as SLURM_ARRAY_TASK_ID counts from 0)
  int count = 1;  ///< N >= 1

  bool whole() const { return count == 1; }
  std::string ToString() const;  ///< "K/N"
  void Check() const;            ///< throws InputError("", "--shard", ...) unless 0 <= K < N
};

/// Parses "K/N" (decimal, 0 <= K < N <= 100000); throws InputError(`where`, "--shard",
/// "K/N with 0 <= K < N") for anything else, e.g. "3/3", "1-2", "a/b".
Shard ParseShard(const std::string& text, const std::string& where = "");

/// Deterministic assignment of work units to `count` shards, balanced by cost: units are taken
/// from the costliest down (ties: lower index first) and each goes to the shard with the least
/// cost so far (ties: lower shard). Depends only on `costs` and `count`, so every shard computes
/// the same partition on its own. Returns the shard of each unit. Precondition: count >= 1,
/// costs >= 0.
std::vector<int> AssignShards(const std::vector<double>& costs, int count);

/// The units AssignShards gives `shard` (checked), ascending: what one shard's process does.
std::vector<size_t> UnitsOfShard(const std::vector<double>& costs, const Shard& shard);

}  // namespace rrbench
