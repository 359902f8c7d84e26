#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rrbench {

/// A tracking episode: one object instance of one video, tracked from `first_image` (where it
/// is well visible; the tracker is initialised there with the ground truth) to `last_image`.
struct EpisodeInfo {
  int episode_id = 0;
  int obj_id = 0;
  int gt_index = 0;  ///< position of the instance in scene_gt.json's per-image lists
  int first_image = 0;
  int last_image = 0;
};

/// Why an object stopped being visible.
enum class EventKind { kPartialOcclusion, kFullOcclusion, kOutOfView };

/// "partial_occlusion", "full_occlusion" or "out_of_view".
std::string EventKindName(EventKind kind);
/// Inverse of EventKindName; throws InputError (naming `source` and `field`) for another string.
EventKind ParseEventKind(const std::string& name, const std::string& source,
                         const std::string& field);

/// A lost-reappear event: the object is last visible at `last_visible_image`, not visible in
/// between, and visible again from `reappear_image` on.
struct LostReappearEvent {
  int event_id = 0;
  int obj_id = 0;
  int gt_index = 0;
  int episode_id = 0;  ///< the episode the event falls in
  int last_visible_image = 0;
  int reappear_image = 0;
  EventKind kind = EventKind::kFullOcclusion;
};

/// The rrbench extension file episodes.json of one scene folder (docs/episode_format.md).
struct SceneEpisodes {
  std::vector<EpisodeInfo> episodes;
  std::vector<LostReappearEvent> events;
};

/// Reads `scene_dir`/episodes.json; throws InputError naming the file and key path when it is
/// missing, malformed, or has an unknown key, a wrong type or an inconsistent range
/// (first_image > last_image, reappear_image <= last_visible_image, an unknown episode_id).
SceneEpisodes ReadSceneEpisodes(const std::filesystem::path& scene_dir);

/// Writes `scene_dir`/episodes.json atomically.
void WriteSceneEpisodes(const SceneEpisodes& episodes, const std::filesystem::path& scene_dir);

}  // namespace rrbench
