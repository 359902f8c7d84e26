#pragma once

#include <string>
#include <vector>

#include "dataset/bop/episodes.h"

namespace rrbench {

/// How much of one object instance the camera sees in one image, in pixels.
struct VisibilitySample {
  int image_id = 0;
  int px_count_visib = 0;      ///< visible pixels (BOP's px_count_visib)
  int px_count_all = 0;        ///< pixels of the object alone inside the image (BOP's px_count_all)
  int px_count_unclipped = 0;  ///< pixels of the object alone on an unbounded image plane
                               ///< (in front of the camera); >= px_count_all
};

/// Rules that turn visibility into episodes and lost-reappear events (docs/scenarios.md).
///
/// The visible share of an image is px_count_visib / px_count_unclipped: the part of the whole
/// silhouette the camera sees, so that leaving the image counts as becoming invisible. The object
/// is *lost* in an image where the share is below `lost_below` or fewer than `min_pixels` pixels
/// are visible, and *visible* where the share is at least `visible_above` and at least
/// `min_pixels` are visible (hysteresis between the two).
struct EventAnnotationOptions {
  double lost_below = 0.1;
  double visible_above = 0.3;
  int min_pixels = 50;
  /// Shortest run of lost images that makes an event.
  int min_lost_frames = 3;
  /// An episode starts at the first image of `well_visible_frames` consecutive images whose
  /// share is at least `well_visible_above` with at least `well_visible_pixels` pixels.
  double well_visible_above = 0.6;
  int well_visible_pixels = 400;
  int well_visible_frames = 3;
  /// Of the lost images, the share where less than half of the silhouette lies inside the image
  /// at which the event counts as out_of_view rather than an occlusion.
  double out_of_view_share = 0.5;
  /// An event is annotated only when the episode holds at least this many images from its
  /// reappearance on (the reappearance image included), so that the metrics' success window
  /// (`rrbench eval --event-window`, 10) lies inside the episode; later events are left out.
  int frames_after_reappear = 10;

  /// Throws InputError (naming `source`) for a threshold outside [0, 1], lost_below >
  /// visible_above, or a count below 1.
  void Check(const std::string& source = "") const;
};

/// The episode of one object instance over a video: from the first well-visible image to the
/// last image, or none when the object is never well visible. `samples` are in image order.
bool FindEpisode(const std::vector<VisibilitySample>& samples, const EventAnnotationOptions& options,
                 EpisodeInfo& episode);

/// The lost-reappear events of one object instance within [first_image, last_image]: each gap
/// between two visible images that holds at least `min_lost_frames` lost images (images in the
/// hysteresis band between lost and visible neither make nor break a gap). `last_visible_image`
/// is the visible image before the gap, `reappear_image` the visible image after it. Kind: out_of_view when the object is mostly outside the image in at least
/// `out_of_view_share` of the lost images; else full_occlusion when some lost image shows no
/// pixel of it; else partial_occlusion. Events whose reappearance image is followed by fewer than
/// `frames_after_reappear` - 1 images of the episode are left out. Events get ids from `first_event_id` on.
std::vector<LostReappearEvent> FindEvents(const std::vector<VisibilitySample>& samples, const EpisodeInfo& episode,
                                          const EventAnnotationOptions& options, int first_event_id = 0);

}  // namespace rrbench
