#include "dataset/bop/episodes.h"

#include <map>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/json_io.h"

namespace rrbench {

std::string EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kPartialOcclusion: return "partial_occlusion";
    case EventKind::kFullOcclusion: return "full_occlusion";
    case EventKind::kOutOfView: return "out_of_view";
  }
  return "unknown";
}

EventKind ParseEventKind(const std::string& name, const std::string& source, const std::string& field) {
  for (EventKind kind : {EventKind::kPartialOcclusion, EventKind::kFullOcclusion, EventKind::kOutOfView}) {
    if (EventKindName(kind) == name) return kind;
  }
  throw InputError(source, field,
                   "expected partial_occlusion, full_occlusion or out_of_view (got \"" + name + "\")");
}

SceneEpisodes ReadSceneEpisodes(const std::filesystem::path& scene_dir) {
  const std::filesystem::path path = scene_dir / "episodes.json";
  const nlohmann::json document = ReadJsonFile(path);
  const JsonReader root(document, path.string());
  root.RejectUnknownKeys({"format_version", "episodes", "events"});
  if (root["format_version"].Int() != 1) root["format_version"].Fail("expected format version 1");
  SceneEpisodes result;
  std::map<int, const EpisodeInfo*> by_id;
  const JsonReader episodes = root["episodes"];
  for (size_t i = 0; i < episodes.Size(); ++i) {
    const JsonReader entry = episodes[i];
    entry.RejectUnknownKeys({"episode_id", "obj_id", "gt_index", "first_image", "last_image"});
    EpisodeInfo episode;
    episode.episode_id = entry["episode_id"].Int();
    episode.obj_id = entry["obj_id"].Int();
    episode.gt_index = entry["gt_index"].Int();
    episode.first_image = entry["first_image"].Int();
    episode.last_image = entry["last_image"].Int();
    if (episode.gt_index < 0) entry["gt_index"].Fail("expected a non-negative index");
    if (episode.first_image > episode.last_image) entry["last_image"].Fail("expected last_image >= first_image");
    result.episodes.push_back(episode);
  }
  for (const EpisodeInfo& episode : result.episodes) {
    if (!by_id.emplace(episode.episode_id, &episode).second) {
      throw InputError(path.string(), "episodes", "expected unique episode_id values (" +
                                                      std::to_string(episode.episode_id) + " repeats)");
    }
  }
  const JsonReader events = root["events"];
  for (size_t i = 0; i < events.Size(); ++i) {
    const JsonReader entry = events[i];
    entry.RejectUnknownKeys({"event_id", "obj_id", "gt_index", "episode_id", "last_visible_image",
                             "reappear_image", "kind"});
    LostReappearEvent event;
    event.event_id = entry["event_id"].Int();
    event.obj_id = entry["obj_id"].Int();
    event.gt_index = entry["gt_index"].Int();
    event.episode_id = entry["episode_id"].Int();
    event.last_visible_image = entry["last_visible_image"].Int();
    event.reappear_image = entry["reappear_image"].Int();
    event.kind = ParseEventKind(entry["kind"].String(), path.string(), entry["kind"].path());
    if (event.reappear_image <= event.last_visible_image) {
      entry["reappear_image"].Fail("expected reappear_image > last_visible_image");
    }
    const auto episode = by_id.find(event.episode_id);
    if (episode == by_id.end()) entry["episode_id"].Fail("expected the id of an episode of this file");
    if (episode->second->obj_id != event.obj_id || episode->second->gt_index != event.gt_index) {
      entry["episode_id"].Fail("expected an episode of the same obj_id and gt_index");
    }
    result.events.push_back(event);
  }
  return result;
}

void WriteSceneEpisodes(const SceneEpisodes& episodes, const std::filesystem::path& scene_dir) {
  nlohmann::ordered_json document;
  document["format_version"] = 1;
  document["episodes"] = nlohmann::ordered_json::array();
  for (const EpisodeInfo& episode : episodes.episodes) {
    nlohmann::ordered_json entry;
    entry["episode_id"] = episode.episode_id;
    entry["obj_id"] = episode.obj_id;
    entry["gt_index"] = episode.gt_index;
    entry["first_image"] = episode.first_image;
    entry["last_image"] = episode.last_image;
    document["episodes"].push_back(entry);
  }
  document["events"] = nlohmann::ordered_json::array();
  for (const LostReappearEvent& event : episodes.events) {
    nlohmann::ordered_json entry;
    entry["event_id"] = event.event_id;
    entry["obj_id"] = event.obj_id;
    entry["gt_index"] = event.gt_index;
    entry["episode_id"] = event.episode_id;
    entry["last_visible_image"] = event.last_visible_image;
    entry["reappear_image"] = event.reappear_image;
    entry["kind"] = EventKindName(event.kind);
    document["events"].push_back(entry);
  }
  WriteFileAtomically(scene_dir / "episodes.json", document.dump(2) + "\n");
}

}  // namespace rrbench
