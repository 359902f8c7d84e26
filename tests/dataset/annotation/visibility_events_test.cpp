#include "dataset/annotation/visibility_events.h"

#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"

namespace rrbench {
namespace {

// A timeline from a string: 'V' fully visible, 'p' a sliver visible (partial occlusion),
// 'o' hidden in view (full occlusion), 'x' outside the image, 'h' half visible (hysteresis band).
std::vector<VisibilitySample> Timeline(const std::string& code) {
  std::vector<VisibilitySample> samples;
  for (size_t i = 0; i < code.size(); ++i) {
    VisibilitySample sample;
    sample.image_id = static_cast<int>(i) + 10;
    sample.px_count_unclipped = 1000;
    sample.px_count_all = 1000;
    switch (code[i]) {
      case 'V': sample.px_count_visib = 1000; break;
      case 'h': sample.px_count_visib = 200; break;
      case 'p': sample.px_count_visib = 60; break;
      case 'o': sample.px_count_visib = 0; break;
      case 'x': sample.px_count_visib = 0; sample.px_count_all = 100; break;
    }
    samples.push_back(sample);
  }
  return samples;
}

EpisodeInfo Episode(const std::vector<VisibilitySample>& samples) {
  EpisodeInfo episode;
  episode.obj_id = 4;
  episode.gt_index = 1;
  REQUIRE(FindEpisode(samples, EventAnnotationOptions(), episode));
  return episode;
}

// The default rules, but events count up to the episode's last image: these timelines are short.
EventAnnotationOptions AnyWindow() {
  EventAnnotationOptions options;
  options.frames_after_reappear = 1;
  return options;
}

TEST_CASE("Episodes start at the first well-visible run of images", "[visibility_events]") {
  const auto samples = Timeline("oohVhVVVVoooVV");
  const EpisodeInfo episode = Episode(samples);
  CHECK(episode.first_image == 15);
  CHECK(episode.last_image == 23);
  EpisodeInfo none;
  CHECK_FALSE(FindEpisode(Timeline("ooohhhVVoo"), EventAnnotationOptions(), none));
}

TEST_CASE("Events get their frames and kind from the lost images", "[visibility_events]") {
  SECTION("a full occlusion") {
    const auto samples = Timeline("VVVVhoooohVVV");
    const auto events = FindEvents(samples, Episode(samples), AnyWindow(), 7);
    REQUIRE(events.size() == 1);
    CHECK(events[0].event_id == 7);
    CHECK(events[0].last_visible_image == 13);
    CHECK(events[0].reappear_image == 20);
    CHECK(events[0].kind == EventKind::kFullOcclusion);
    CHECK(events[0].obj_id == 4);
    CHECK(events[0].gt_index == 1);
  }
  SECTION("a partial occlusion never hides it completely") {
    const auto samples = Timeline("VVVVpppppVVV");
    const auto events = FindEvents(samples, Episode(samples), AnyWindow());
    REQUIRE(events.size() == 1);
    CHECK(events[0].kind == EventKind::kPartialOcclusion);
    CHECK(events[0].last_visible_image == 13);
    CHECK(events[0].reappear_image == 19);
  }
  SECTION("leaving the image is out_of_view") {
    const auto samples = Timeline("VVVVxxxxxoVV");
    const auto events = FindEvents(samples, Episode(samples), AnyWindow());
    REQUIRE(events.size() == 1);
    CHECK(events[0].kind == EventKind::kOutOfView);
  }
  SECTION("short dips and hysteresis make no event") {
    const auto samples = Timeline("VVVVooVVVhhhhVVV");
    CHECK(FindEvents(samples, Episode(samples), AnyWindow()).empty());
  }
  SECTION("no reappearance, no event") {
    const auto samples = Timeline("VVVVoooooooo");
    CHECK(FindEvents(samples, Episode(samples), AnyWindow()).empty());
  }
  SECTION("two events in one episode") {
    const auto samples = Timeline("VVVoooVVVxxxxVV");
    const auto events = FindEvents(samples, Episode(samples), AnyWindow());
    REQUIRE(events.size() == 2);
    CHECK(events[0].reappear_image == 16);
    CHECK(events[1].last_visible_image == 18);
    CHECK(events[1].kind == EventKind::kOutOfView);
    CHECK(events[1].event_id == 1);
  }
}

TEST_CASE("Events whose success window runs past the episode's end are left out", "[visibility_events]") {
  // Reappears at image 19; the episode ends at 19 + 9 = 28 in the first timeline, at 27 in the second.
  const auto fits = Timeline("VVVVoooooVVVVVVVVVV");
  const auto short_by_one = Timeline("VVVVoooooVVVVVVVVV");
  EventAnnotationOptions options;
  REQUIRE(options.frames_after_reappear == 10);
  const auto kept = FindEvents(fits, Episode(fits), options);
  REQUIRE(kept.size() == 1);
  CHECK(kept[0].reappear_image == 19);
  CHECK(FindEvents(short_by_one, Episode(short_by_one), options).empty());
  options.frames_after_reappear = 9;
  CHECK(FindEvents(short_by_one, Episode(short_by_one), options).size() == 1);
  options.frames_after_reappear = 0;
  CHECK_THROWS_AS(options.Check(), InputError);
}

TEST_CASE("Bad annotation options are rejected", "[visibility_events]") {
  EventAnnotationOptions options;
  options.lost_below = 0.5;
  options.visible_above = 0.3;
  CHECK_THROWS_WITH(options.Check("mini.json"), Catch::Contains("mini.json") && Catch::Contains("lost_below"));
  options = EventAnnotationOptions();
  options.min_lost_frames = 0;
  CHECK_THROWS_AS(options.Check(), InputError);
  CHECK_NOTHROW(EventAnnotationOptions().Check());
}

}  // namespace
}  // namespace rrbench
