#include "metrics/error_parts.h"

#include <cstdio>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "metrics/error_cache.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

namespace {

fs::path PartPath(const fs::path& parts_dir, const GtEpisode& episode) {
  char name[40];
  std::snprintf(name, sizeof(name), "%06d_%06d.csv", episode.scene_id, episode.info.episode_id);
  return parts_dir / name;
}

/// The part's text when it is complete and carries `comment` as its first line, else "".
std::string ReadPart(const fs::path& path, const std::string& comment) {
  std::error_code error;
  if (!fs::exists(path, error)) return "";
  std::string text = ReadFileToString(path);
  const std::string first = "# " + comment + "\n";
  if (text.rfind(first, 0) != 0) return "";
  return text;
}

}  // namespace

fs::path FrameErrorPartsDir(const fs::path& out_dir, const std::string& signature) {
  return out_dir / ("frame_errors." + signature + ".parts");
}

std::vector<size_t> ShardEpisodes(const GroundTruth& truth, const Shard& shard) {
  std::vector<double> costs;
  for (const GtEpisode& episode : truth.episodes) costs.push_back(static_cast<double>(episode.frames.size()));
  return UnitsOfShard(costs, shard);
}

ErrorShardReport ComputeFrameErrorShard(const GroundTruth& truth, const std::map<int, ObjectModel>& models,
                                        const MatchedResults& results, const ErrorOptions& options,
                                        const fs::path& out_dir, const std::string& signature, const Shard& shard) {
  ErrorShardReport report;
  report.parts_dir = FrameErrorPartsDir(out_dir, signature);
  const std::string comment = FrameErrorComment(signature);
  for (size_t index : ShardEpisodes(truth, shard)) {
    ++report.episodes;
    const GtEpisode& episode = truth.episodes[index];
    const fs::path part = PartPath(report.parts_dir, episode);
    if (!ReadPart(part, comment).empty()) continue;
    GroundTruth one;
    one.families = truth.families;
    one.objects = truth.objects;
    one.episodes = {episode};
    WriteFrameErrorsCsv(ComputeFrameErrors(one, models, results, options), part, comment);
    ++report.computed;
  }
  return report;
}

std::vector<FrameErrorRecord> MergeFrameErrorParts(const GroundTruth& truth, const fs::path& out_dir,
                                                   const std::string& signature, const fs::path& cache_path) {
  const fs::path parts_dir = FrameErrorPartsDir(out_dir, signature);
  const std::string comment = FrameErrorComment(signature);
  std::string merged;
  std::vector<std::string> missing;
  for (const GtEpisode& episode : truth.episodes) {
    const fs::path part = PartPath(parts_dir, episode);
    const std::string text = ReadPart(part, comment);
    if (text.empty()) {
      missing.push_back(part.stem().string());
      continue;
    }
    // Line 1 is the comment, line 2 the header: kept once, from the first part.
    const size_t comment_end = text.find('\n');
    const size_t header_end = text.find('\n', comment_end + 1);
    if (header_end == std::string::npos) {
      missing.push_back(part.stem().string());
      continue;
    }
    merged += merged.empty() ? text : text.substr(header_end + 1);
  }
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 5) list += ", ...";
    throw InputError(parts_dir.string(), "--merge",
                     "a part of every episode under this signature, written by its shard (" +
                         std::to_string(missing.size()) + " of " + std::to_string(truth.episodes.size()) +
                         " missing: " + list + "; rerun their shards with the same options)");
  }
  if (merged.empty()) {
    WriteFrameErrorsCsv({}, cache_path, comment);  // no episodes
  } else {
    WriteFileAtomically(cache_path, merged);
  }
  std::string found;
  return ReadFrameErrorsCsv(cache_path, &found);
}

}  // namespace rrbench::metrics
