#include "dataset/annotation/visibility_events.h"

#include <cmath>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

double VisibleShare(const VisibilitySample& sample) {
  return sample.px_count_unclipped > 0 ? static_cast<double>(sample.px_count_visib) / sample.px_count_unclipped : 0.0;
}

bool IsLost(const VisibilitySample& sample, const EventAnnotationOptions& options) {
  return VisibleShare(sample) < options.lost_below || sample.px_count_visib < options.min_pixels;
}

bool IsVisible(const VisibilitySample& sample, const EventAnnotationOptions& options) {
  return VisibleShare(sample) >= options.visible_above && sample.px_count_visib >= options.min_pixels;
}

bool MostlyOutOfView(const VisibilitySample& sample) {
  return sample.px_count_unclipped == 0 || 2 * sample.px_count_all < sample.px_count_unclipped;
}

}  // namespace

void EventAnnotationOptions::Check(const std::string& source) const {
  auto unit = [&](double value, const char* name) {
    if (!(value >= 0.0 && value <= 1.0)) throw InputError(source, name, "expected a share in [0, 1]");
  };
  unit(lost_below, "lost_below");
  unit(visible_above, "visible_above");
  unit(well_visible_above, "well_visible_above");
  unit(out_of_view_share, "out_of_view_share");
  if (lost_below > visible_above) throw InputError(source, "lost_below", "expected lost_below <= visible_above");
  auto count = [&](int value, const char* name) {
    if (value < 1) throw InputError(source, name, "expected a count of at least 1");
  };
  count(min_lost_frames, "min_lost_frames");
  count(well_visible_frames, "well_visible_frames");
  count(frames_after_reappear, "frames_after_reappear");
  if (min_pixels < 0 || well_visible_pixels < 0) throw InputError(source, "min_pixels", "expected a pixel count >= 0");
}

bool FindEpisode(const std::vector<VisibilitySample>& samples, const EventAnnotationOptions& options,
                 EpisodeInfo& episode) {
  int run = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const bool well_visible = VisibleShare(samples[i]) >= options.well_visible_above &&
                              samples[i].px_count_visib >= options.well_visible_pixels;
    run = well_visible ? run + 1 : 0;
    if (run == options.well_visible_frames) {
      episode.first_image = samples[i + 1 - run].image_id;
      episode.last_image = samples.back().image_id;
      return true;
    }
  }
  return false;
}

std::vector<LostReappearEvent> FindEvents(const std::vector<VisibilitySample>& samples, const EpisodeInfo& episode,
                                          const EventAnnotationOptions& options, int first_event_id) {
  // The samples of the episode, then every gap between two visible images that holds at least
  // min_lost_frames lost images.
  std::vector<const VisibilitySample*> range;
  for (const VisibilitySample& sample : samples) {
    if (sample.image_id >= episode.first_image && sample.image_id <= episode.last_image) range.push_back(&sample);
  }
  std::vector<LostReappearEvent> events;
  int previous_visible = -1;
  for (int i = 0; i < static_cast<int>(range.size()); ++i) {
    if (!IsVisible(*range[i], options)) continue;
    if (previous_visible >= 0 && i > previous_visible + 1) {
      int lost = 0, out_of_view = 0;
      bool fully_hidden = false;
      for (int k = previous_visible + 1; k < i; ++k) {
        if (!IsLost(*range[k], options)) continue;
        ++lost;
        if (MostlyOutOfView(*range[k])) ++out_of_view;
        if (range[k]->px_count_visib == 0) fully_hidden = true;
      }
      const bool window_fits = range[i]->image_id + options.frames_after_reappear - 1 <= episode.last_image;
      if (lost >= options.min_lost_frames && window_fits) {
        LostReappearEvent event;
        event.event_id = first_event_id + static_cast<int>(events.size());
        event.obj_id = episode.obj_id;
        event.gt_index = episode.gt_index;
        event.episode_id = episode.episode_id;
        event.last_visible_image = range[previous_visible]->image_id;
        event.reappear_image = range[i]->image_id;
        event.kind = out_of_view >= std::ceil(options.out_of_view_share * lost) ? EventKind::kOutOfView
                     : fully_hidden                                             ? EventKind::kFullOcclusion
                                                                                : EventKind::kPartialOcclusion;
        events.push_back(event);
      }
    }
    previous_visible = i;
  }
  return events;
}

}  // namespace rrbench
