#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "metrics/frame_errors.h"
#include "metrics/object_models.h"

namespace rrbench::metrics {

/// A 64-bit FNV-1a hash of everything fed to it, as 16 hex digits: the signature that per-frame
/// errors are cached under (as bop_toolkit names its error files by their parameters).
class Signature {
 public:
  void Add(const std::string& text);  ///< the bytes and a separator, so "ab"+"c" != "a"+"bc"
  void AddNumber(double value);       ///< round-trip text of the number
  void AddFile(const std::filesystem::path& path);  ///< the file's name and whole content
  std::string Hex() const;

 private:
  uint64_t hash_ = 1469598103934665603ull;
};

/// Version of the error computation; bump it when ComputeFrameErrors changes its output.
constexpr const char* kFrameErrorsVersion = "rrbench-frame-errors/2";

/// The signature of one method's frame errors: kFrameErrorsVersion, the error and model-point
/// options, the content of every results file, and the benchmark files the errors depend on
/// (benchmark.json; scene_gt, scene_gt_info and episodes.json of each scene with an episode;
/// models_info.json and each tracked object's PLY). benchmark.json, scene_gt_info and
/// episodes.json are read from `annotation_dir` when it is not empty (GroundTruthSources); a target
/// list `targets_file`, when not empty, enters too.
std::string FrameErrorSignature(const std::vector<std::filesystem::path>& result_files,
                                const std::filesystem::path& bench_dir, const GroundTruth& truth,
                                const ErrorOptions& errors, const ModelPointOptions& model_points,
                                const std::filesystem::path& annotation_dir = {},
                                const std::filesystem::path& targets_file = {});

/// The first-line comment of a frame-errors CSV cached under `signature` (with kFrameErrorsVersion).
std::string FrameErrorComment(const std::string& signature);

/// `out_dir`/frame_errors.<signature>.csv.
std::filesystem::path FrameErrorCachePath(const std::filesystem::path& out_dir, const std::string& signature);

/// The records cached at `path` when that file exists and its comment line names `signature`;
/// otherwise `compute()`'s records, written to `path` (atomically) before they are returned.
/// `hit`, when given, tells which happened.
std::vector<FrameErrorRecord> CachedFrameErrors(const std::filesystem::path& path, const std::string& signature,
                                                const std::function<std::vector<FrameErrorRecord>()>& compute,
                                                bool* hit = nullptr);

}  // namespace rrbench::metrics
