#include "dataset/annotation/scene_annotation.h"

#include <map>

#include "dataset/core/input_error.h"

namespace rrbench {

std::vector<VisibilitySample> VisibilityTimeline(const BopScene& scene, int gt_index) {
  std::vector<VisibilitySample> samples;
  for (const auto& [image_id, infos] : scene.gt_info) {
    if (gt_index >= static_cast<int>(infos.size())) continue;
    const GtInfo& info = infos[gt_index];
    VisibilitySample sample;
    sample.image_id = image_id;
    sample.px_count_visib = info.px_count_visib;
    sample.px_count_unclipped = info.px_count_all;
    sample.px_count_all = info.extra.value("px_count_in_image", info.px_count_all);
    samples.push_back(sample);
  }
  return samples;
}

SceneEpisodes AnnotateScene(const BopScene& scene, const EventAnnotationOptions& options, int& next_episode,
                            int& next_event, const std::string& source) {
  SceneEpisodes result;
  // The object of each gt index, checked to be the same wherever the index appears.
  std::map<int, int> obj_of_index;
  for (const auto& [image_id, poses] : scene.gt) {
    for (size_t gt_index = 0; gt_index < poses.size(); ++gt_index) {
      const auto [it, inserted] = obj_of_index.emplace(static_cast<int>(gt_index), poses[gt_index].obj_id);
      if (!inserted && it->second != poses[gt_index].obj_id) {
        throw InputError(source, std::to_string(image_id) + "[" + std::to_string(gt_index) + "].obj_id",
                         "obj_id " + std::to_string(it->second) +
                             " as in the scene's other images (a gt index names one object instance throughout a scene)");
      }
    }
  }
  for (const auto& [gt_index, obj_id] : obj_of_index) {
    const std::vector<VisibilitySample> samples = VisibilityTimeline(scene, gt_index);
    EpisodeInfo episode;
    episode.obj_id = obj_id;
    episode.gt_index = gt_index;
    if (!FindEpisode(samples, options, episode)) continue;
    episode.episode_id = next_episode++;
    const std::vector<LostReappearEvent> events = FindEvents(samples, episode, options, next_event);
    next_event += static_cast<int>(events.size());
    result.episodes.push_back(episode);
    result.events.insert(result.events.end(), events.begin(), events.end());
  }
  return result;
}

SceneEpisodes AnnotateScene(const std::filesystem::path& scene_dir, const EventAnnotationOptions& options,
                            int& next_episode, int& next_event) {
  return AnnotateScene(ReadBopScene(scene_dir), options, next_episode, next_event,
                       (scene_dir / "scene_gt.json").string());
}

}  // namespace rrbench
