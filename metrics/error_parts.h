#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "dataset/core/shard.h"
#include "metrics/frame_errors.h"
#include "metrics/ground_truth.h"
#include "metrics/results_loading.h"

namespace rrbench::metrics {

/// `rrbench eval --shard K/N`'s error stage split by episode. The parts of a signature live in
/// `out_dir`/frame_errors.<signature>.parts/<scene_id>_<episode_id>.csv, each a frame-errors CSV
/// (WriteFrameErrorsCsv) of one episode under the signature's comment, so parts of other
/// results, benchmarks or error options never mix and a shard rerun keeps what is complete.
std::filesystem::path FrameErrorPartsDir(const std::filesystem::path& out_dir, const std::string& signature);

/// The episodes (indices into `truth.episodes`) of shard `shard`: AssignShards over their frame
/// counts, so the partition depends only on the ground truth.
std::vector<size_t> ShardEpisodes(const GroundTruth& truth, const Shard& shard);

/// What a shard of the error stage did.
struct ErrorShardReport {
  int episodes = 0;  ///< episodes of the shard
  int computed = 0;  ///< of them computed now (the others were complete)
  std::filesystem::path parts_dir;
};

/// Computes the frame errors of shard `shard`'s episodes that have no complete part yet and
/// writes one part per episode, atomically. `models` must hold every object of the shard's
/// episodes. The records equal those ComputeFrameErrors gives the same episodes in one run.
ErrorShardReport ComputeFrameErrorShard(const GroundTruth& truth, const std::map<int, ObjectModel>& models,
                                        const MatchedResults& results, const ErrorOptions& options,
                                        const std::filesystem::path& out_dir, const std::string& signature,
                                        const Shard& shard);

/// The shards' parts of every episode joined, in `truth.episodes` order, into the frame-error
/// cache file `cache_path` (FrameErrorCachePath), as text, so it holds the bytes one unsharded
/// run writes; returns its records. Throws InputError naming the parts folder and the missing
/// episodes when a part is missing or belongs to another signature.
std::vector<FrameErrorRecord> MergeFrameErrorParts(const GroundTruth& truth, const std::filesystem::path& out_dir,
                                                   const std::string& signature,
                                                   const std::filesystem::path& cache_path);

}  // namespace rrbench::metrics
