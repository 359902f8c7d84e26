#include "metrics/results_loading.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "dataset/core/atomic_file.h"
#include "dataset/core/decimal_id.h"
#include "dataset/core/file_rotation.h"
#include "dataset/core/input_error.h"

namespace rrbench::metrics {

namespace fs = std::filesystem;

namespace {

std::string Key(const FrameResult& result) {
  return "scene_id " + std::to_string(result.scene_id) + " im_id " + std::to_string(result.im_id) +
         " obj_id " + std::to_string(result.obj_id);
}

std::string MethodFromName(const fs::path& path) {
  const std::string stem = path.stem().string();
  const size_t underscore = stem.find('_');
  return underscore == std::string::npos || underscore == 0 ? stem : stem.substr(0, underscore);
}

std::vector<FrameResult> ReadResultsFile(const fs::path& path) {
  const std::string extension = path.extension().string();
  if (extension == ".jsonl") return ReadResultsJsonl(path);
  if (extension == ".csv") return ReadBopResultsCsv(path);
  throw InputError(path.string(), "", "a .jsonl or .csv results file");
}

Rigid3d ReadObInCamFile(const fs::path& path, bool* projected) {
  std::istringstream stream(ReadFileToString(path));
  std::vector<double> values;
  std::string token;
  while (stream >> token) {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) {
      throw InputError(path.string(), "", "numbers only (got \"" + token + "\")");
    }
    if (!std::isfinite(value)) throw InputError(path.string(), "", "finite numbers (got \"" + token + "\")");
    values.push_back(value);
  }
  if (values.size() != 16 && values.size() != 12) {
    throw InputError(path.string(), "", "a 4x4 (or 3x4) matrix of 16 (12) numbers (got " +
                                            std::to_string(values.size()) + ")");
  }
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  for (size_t i = 0; i < values.size(); ++i) matrix(i / 4, i % 4) = values[i];
  if (values.size() == 16 && !matrix.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-6)) {
    throw InputError(path.string(), "row 4", "0 0 0 1");
  }
  Rigid3d pose = Rigid3d::FromMatrix(matrix);
  const FileRotation rotation = CheckFileRotation(pose.rotation, path.string(), "rotation");
  pose.rotation = rotation.rotation;
  *projected = rotation.projected;
  return pose;
}

}  // namespace

std::vector<FrameResult> ReadObInCamFolder(const fs::path& folder, int scene_id, int obj_id) {
  std::vector<FrameResult> results;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".txt") continue;
    const std::optional<int> im_id = ParseDecimalId(entry.path().stem().string());
    if (!im_id) throw InputError(entry.path().string(), "", "a file named <im_id>.txt with a decimal image id");
    FrameResult result;
    result.scene_id = scene_id;
    result.obj_id = obj_id;
    result.im_id = *im_id;
    result.score = 1.0;
    result.cam_from_obj = ReadObInCamFile(entry.path(), &result.rotation_projected);
    results.push_back(result);
  }
  std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) { return a.im_id < b.im_id; });
  return results;
}

MethodResults LoadResults(const fs::path& path, const std::string& method) {
  MethodResults loaded;
  if (!fs::exists(path)) throw InputError(path.string(), "", "an existing results file or folder");
  if (fs::is_regular_file(path)) {
    loaded.method = method.empty() ? MethodFromName(path) : method;
    loaded.results = ReadResultsFile(path);
    loaded.files = {path};
    return loaded;
  }
  loaded.method = method.empty() ? path.filename().string() : method;
  if (loaded.method.empty()) loaded.method = path.parent_path().filename().string();
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
    const std::string extension = entry.path().extension().string();
    if (entry.is_regular_file() && (extension == ".jsonl" || extension == ".csv")) files.push_back(entry.path());
  }
  if (files.size() > 1) {
    throw InputError(path.string(), "", "one results file (.jsonl or .csv), found " + std::to_string(files.size()));
  }
  if (files.size() == 1) {
    if (method.empty()) loaded.method = MethodFromName(files[0]);
    loaded.results = ReadResultsFile(files[0]);
    loaded.files = files;
    return loaded;
  }
  std::vector<fs::path> folders;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(path)) {
    if (entry.is_directory() && entry.path().filename() == "ob_in_cam") folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) {
    throw InputError(path.string(), "", "a .jsonl or .csv results file, or <scene_id>_<obj_id>/ob_in_cam/ folders");
  }
  for (const fs::path& folder : folders) {
    const std::string parent = folder.parent_path().filename().string();
    const size_t underscore = parent.find('_');
    const std::optional<int> scene_id = ParseDecimalId(std::string_view(parent).substr(0, underscore));
    const std::optional<int> obj_id =
        underscore == std::string::npos ? std::nullopt : ParseDecimalId(std::string_view(parent).substr(underscore + 1));
    if (!scene_id || !obj_id) throw InputError(folder.string(), "", "a parent folder named <scene_id>_<obj_id>");
    const std::vector<FrameResult> frames = ReadObInCamFolder(folder, *scene_id, *obj_id);
    loaded.results.insert(loaded.results.end(), frames.begin(), frames.end());
    for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
      if (entry.is_regular_file() && entry.path().extension() == ".txt") loaded.files.push_back(entry.path());
    }
  }
  std::sort(loaded.files.begin(), loaded.files.end());
  return loaded;
}

MatchedResults MatchResults(const std::vector<FrameResult>& results, const GroundTruth& truth,
                            const std::string& source) {
  // (scene_id, obj_id, im_id) -> episodes holding that image; (scene_id, episode_id) -> episode.
  std::map<std::tuple<int, int, int>, std::vector<int>> by_image;
  std::map<std::pair<int, int>, const GtEpisode*> by_episode;
  std::set<int> scenes;
  for (const GtEpisode& episode : truth.episodes) {
    by_episode[{episode.scene_id, episode.info.episode_id}] = &episode;
    for (const GtFrame& frame : episode.frames) {
      by_image[{episode.scene_id, episode.info.obj_id, frame.im_id}].push_back(episode.info.episode_id);
    }
    scenes.insert(episode.scene_id);
  }
  MatchedResults matched;
  for (const FrameResult& result : results) {
    const std::string key = Key(result);
    if (!truth.objects.count(result.obj_id)) {
      throw InputError(source, key, "an obj_id of the benchmark (got " + std::to_string(result.obj_id) + ")");
    }
    if (!scenes.count(result.scene_id)) {
      throw InputError(source, key, "a scene_id of the benchmark (got " + std::to_string(result.scene_id) + ")");
    }
    if (result.cam_from_obj) {
      if (!result.cam_from_obj->rotation.allFinite() || !result.cam_from_obj->translation.allFinite()) {
        throw InputError(source, key, "a finite pose");
      }
      if (!IsRotation(result.cam_from_obj->rotation, kResultsRotationTolerance)) {
        throw InputError(source, key, "an orthonormal rotation with determinant 1 (tolerance 1e-3)");
      }
    }
    int episode_id = result.episode_id;
    if (episode_id >= 0) {
      const auto episode = by_episode.find({result.scene_id, episode_id});
      if (episode == by_episode.end()) {
        throw InputError(source, key, "an episode_id of the scene (got " + std::to_string(episode_id) + ")");
      }
      if (episode->second->info.obj_id != result.obj_id) {
        throw InputError(source, key, "obj_id " + std::to_string(episode->second->info.obj_id) + " of episode " +
                                          std::to_string(episode_id));
      }
      const auto holding = by_image.find({result.scene_id, result.obj_id, result.im_id});
      const bool inside = holding != by_image.end() &&
                          std::find(holding->second.begin(), holding->second.end(), episode_id) != holding->second.end();
      if (!inside) {
        ++matched.unmatched;
        continue;
      }
    } else {
      const auto candidates = by_image.find({result.scene_id, result.obj_id, result.im_id});
      if (candidates == by_image.end()) {
        ++matched.unmatched;
        continue;
      }
      if (candidates->second.size() > 1) {
        throw InputError(source, key, "one episode of this object in the image (several match: give episode_id)");
      }
      episode_id = candidates->second.front();
    }
    const ResultKey result_key{result.scene_id, episode_id, result.im_id};
    if (!matched.by_frame.emplace(result_key, result).second) {
      throw InputError(source, key, "one result per episode image (duplicated frame)");
    }
  }
  return matched;
}

}  // namespace rrbench::metrics
