#pragma once

#include <filesystem>
#include <vector>

#include "dataset/annotation/visibility_events.h"
#include "dataset/bop/bop_scene.h"
#include "dataset/bop/episodes.h"

namespace rrbench {

/// The visibility timeline of the instance at `gt_index` from a scene's scene_gt_info: per image
/// that lists the instance, px_count_visib, px_count_all (BOP's, over the extended canvas) as the
/// unclipped count and rrbench's px_count_in_image (px_count_all when absent) as the in-image
/// count. Images in id order.
std::vector<VisibilitySample> VisibilityTimeline(const BopScene& scene, int gt_index);

/// The episodes and lost-reappear events of one scene, from the visibility in its gt_info, by
/// FindEpisode and FindEvents for every object instance (gt index) of the scene. The generator
/// annotates its videos with it and `rrbench track` / `eval` annotate a plain BOP split with it
/// (scene_annotation.h's DeriveSplitAnnotation), so both follow the same rules. A gt index names
/// one instance throughout the scene: throws InputError (naming `source`) when two images give
/// it different obj_ids. Ids count on from `next_episode` and `next_event`, which are advanced.
SceneEpisodes AnnotateScene(const BopScene& scene, const EventAnnotationOptions& options, int& next_episode,
                            int& next_event, const std::string& source = "scene_gt.json");

/// AnnotateScene of the scene folder `scene_dir` (its scene_gt.json and scene_gt_info.json).
SceneEpisodes AnnotateScene(const std::filesystem::path& scene_dir, const EventAnnotationOptions& options,
                            int& next_episode, int& next_event);

}  // namespace rrbench
