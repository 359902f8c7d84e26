#include "metrics/error_cache.h"

#include <cstdio>
#include <set>

#include "dataset/core/atomic_file.h"
#include "dataset/bop/bop_models.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

void Signature::Add(const std::string& text) {
  for (unsigned char c : text) {
    hash_ ^= c;
    hash_ *= 1099511628211ull;
  }
  hash_ ^= 0xff;  // separator byte that no UTF-8 text holds
  hash_ *= 1099511628211ull;
}

void Signature::AddNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  Add(buffer);
}

void Signature::AddFile(const fs::path& path) {
  Add(path.filename().string());
  Add(ReadFileToString(path));
}

std::string Signature::Hex() const {
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(hash_));
  return buffer;
}

std::string FrameErrorSignature(const std::vector<fs::path>& result_files, const fs::path& bench_dir,
                                const GroundTruth& truth, const ErrorOptions& errors,
                                const ModelPointOptions& model_points, const fs::path& annotation_dir,
                                const fs::path& targets_file) {
  const fs::path annotation = annotation_dir.empty() ? bench_dir : annotation_dir;
  Signature signature;
  signature.Add(kFrameErrorsVersion);
  signature.AddNumber(errors.point_threshold_fraction);
  signature.AddNumber(model_points.max_points);
  signature.AddNumber(static_cast<double>(model_points.seed));
  for (const fs::path& file : result_files) signature.AddFile(file);
  signature.AddFile(annotation / "benchmark.json");
  if (!targets_file.empty()) signature.AddFile(targets_file);
  std::set<std::pair<std::string, int>> scenes;
  std::set<int> objects;
  for (const GtEpisode& episode : truth.episodes) {
    scenes.insert({episode.family, episode.scene_id});
    objects.insert(episode.info.obj_id);
  }
  for (const auto& [family, scene_id] : scenes) {
    const fs::path scene_dir = SceneDir(bench_dir, family, scene_id);
    for (const char* file : {"scene_gt.json", "scene_gt_info.json", "episodes.json"}) {
      signature.Add(family + "/" + std::to_string(scene_id));
      signature.AddFile((std::string(file) == "scene_gt.json" ? scene_dir : SceneDir(annotation, family, scene_id)) / file);
    }
  }
  const fs::path models_dir = bench_dir / "models";
  signature.AddFile(models_dir / "models_info.json");
  for (int obj_id : objects) signature.AddFile(ModelPath(models_dir, obj_id));
  return signature.Hex();
}

std::string FrameErrorComment(const std::string& signature) {
  return std::string("signature ") + signature + " " + kFrameErrorsVersion;
}

fs::path FrameErrorCachePath(const fs::path& out_dir, const std::string& signature) {
  return out_dir / ("frame_errors." + signature + ".csv");
}

std::vector<FrameErrorRecord> CachedFrameErrors(const fs::path& path, const std::string& signature,
                                                const std::function<std::vector<FrameErrorRecord>()>& compute,
                                                bool* hit) {
  const std::string comment = FrameErrorComment(signature);
  if (fs::exists(path)) {
    std::string found;
    std::vector<FrameErrorRecord> cached = ReadFrameErrorsCsv(path, &found);
    if (found == comment) {
      if (hit) *hit = true;
      return cached;
    }
  }
  std::vector<FrameErrorRecord> records = compute();
  WriteFrameErrorsCsv(records, path, comment);
  if (hit) *hit = false;
  return records;
}

}  // namespace rrbench::metrics
