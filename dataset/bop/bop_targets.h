#pragma once

#include <filesystem>
#include <set>
#include <tuple>

namespace rrbench {

/// A BOP target list (test_targets_bop19.json): the (scene_id, im_id, obj_id) an evaluation is
/// restricted to. `inst_count` of the file is checked (an integer >= 1) but not used: rrbench
/// tracks every instance of a listed object in a listed image as its own episode.
struct BopTargets {
  std::set<std::tuple<int, int, int>> targets;  ///< (scene_id, im_id, obj_id)
  bool Contains(int scene_id, int im_id, int obj_id) const { return targets.count({scene_id, im_id, obj_id}) > 0; }
};

/// Reads a target list: a JSON array of {"scene_id", "im_id", "obj_id", "inst_count"}. Throws
/// InputError naming the file and key path for a missing file, another shape or a repeated target.
BopTargets ReadBopTargets(const std::filesystem::path& path);

/// The target list BOP keeps beside a dataset's split folders: `dataset_dir`/test_targets_bop19.json
/// when it exists, else an empty path.
std::filesystem::path FindBopTargetsFile(const std::filesystem::path& dataset_dir);

}  // namespace rrbench
