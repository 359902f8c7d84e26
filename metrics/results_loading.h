#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "dataset/bop/results_io.h"
#include "metrics/ground_truth.h"

namespace rrbench::metrics {

/// A method's results as read from disk.
struct MethodResults {
  std::string method;  ///< from --method, else the file or folder name (BOP: the part before '_')
  std::vector<FrameResult> results;
  std::vector<std::filesystem::path> files;  ///< every file read, for the cache signature
};

/// Reads `path`, which is one of
/// - a per-frame JSONL file (`*.jsonl`, rrbench's tracker output),
/// - a BOP results CSV (`*.csv`, `scene_id,im_id,obj_id,score,R,t,time`) from any tracker,
/// - a folder holding exactly one of those, or
/// - a folder of FoundationPose-style outputs: sub-folders `<scene_id>_<obj_id>/ob_in_cam/`
///   (found at any depth) of per-frame text files `<im_id>.txt`, each a 4x4 `cam_from_obj`
///   matrix in metres (numpy.savetxt layout; a 3x4 matrix is accepted too).
/// Throws InputError naming the file and line or field for anything unreadable: a wrong column
/// count, a non-number, NaN or inf, a rotation that is not orthonormal (kResultsRotationTolerance).
MethodResults LoadResults(const std::filesystem::path& path, const std::string& method = "");

/// The frames of one `ob_in_cam` folder for one object of one scene (time unknown, score 1).
std::vector<FrameResult> ReadObInCamFolder(const std::filesystem::path& folder, int scene_id, int obj_id);

/// Results matched to episode images: key (scene_id, episode_id, im_id).
using ResultKey = std::tuple<int, int, int>;
struct MatchedResults {
  std::map<ResultKey, FrameResult> by_frame;
  int unmatched = 0;  ///< results of known objects for images outside every episode (ignored)
};

/// Assigns each result to the episode image it belongs to. A result with an episode_id names its
/// episode; one without is matched by (scene_id, obj_id, im_id). Throws InputError (naming
/// `source`) for a result of an unknown scene or obj_id, a pose with a non-finite value or a
/// rotation that is not orthonormal, an episode_id whose object differs, a result that matches
/// two episodes (the same object twice in a scene: give episode_id), or two results for the same
/// episode image (a duplicated frame). Results for images outside every episode are counted in
/// `unmatched` and otherwise ignored.
MatchedResults MatchResults(const std::vector<FrameResult>& results, const GroundTruth& truth,
                            const std::string& source);

}  // namespace rrbench::metrics
