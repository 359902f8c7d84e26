#include "metrics/recovery_events.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "metrics/aggregation.h"

namespace rrbench::metrics {
namespace {

const std::string kData = RRBENCH_TEST_DATA_DIR "/metrics/";

TEST_CASE("Hand-computed recovery timeline: success, delay, post-recovery scores", "[events]") {
  const std::vector<FrameErrorRecord> records = ReadFrameErrorsCsv(kData + "timeline_case.csv");
  const GroundTruth context = ReadScoringContext(kData + "scoring_context.json");
  REQUIRE(context.events.size() == 3);
  const MethodScores scores = ComputeScores("m", records, context.families, context.objects, context.events, ScoreOptions{});
  REQUIRE(scores.event_outcomes.size() == 3);

  const EventOutcome& first = scores.event_outcomes[0];
  CHECK(first.success);
  CHECK(first.success_image == 113);
  CHECK(first.delay == 3);
  CHECK(first.post_frames == 10);
  CHECK(first.post_adds == Approx(0.945));
  CHECK(first.post_add == Approx(0.77));

  const EventOutcome& second = scores.event_outcomes[1];
  CHECK_FALSE(second.success);  // 0.89 at 124 is below 0.9, and the episode ends at 125
  CHECK(second.delay == -1);
  CHECK(second.post_add == 0.0);
  CHECK(second.post_adds == 0.0);

  const EventOutcome& third = scores.event_outcomes[2];
  CHECK(third.success);  // exactly 0.9 at the reappearance image counts (>=)
  CHECK(third.delay == 0);
  CHECK(third.post_frames == 5);  // cut by the episode's end
  CHECK(third.post_adds == Approx(0.98));
  CHECK(third.post_add == Approx(0.9));

  CHECK(scores.events.events == 3);
  CHECK(scores.events.successes == 2);
  CHECK(scores.events.success_rate == Approx(200.0 / 3.0));
  CHECK(scores.events.post_add == Approx(100.0 * (0.77 + 0.9) / 3.0));
  CHECK(scores.events.post_adds == Approx(100.0 * (0.945 + 0.98) / 3.0));
  CHECK(scores.events.median_delay == Approx(1.5));
  CHECK(scores.kind_events.at("full_occlusion").successes == 2);
  CHECK(scores.kind_events.at("out_of_view").success_rate == 0.0);
}

TEST_CASE("Event windows and the success level are arguments", "[events]") {
  const std::vector<FrameErrorRecord> records = ReadFrameErrorsCsv(kData + "timeline_case.csv");
  const GroundTruth context = ReadScoringContext(kData + "scoring_context.json");
  std::vector<const FrameErrorRecord*> episode7;
  for (const FrameErrorRecord& record : records) {
    if (record.episode_id == 7) episode7.push_back(&record);
  }
  EventOptions options;
  options.window = 3;  // 110..112 never reaches 0.9
  CHECK_FALSE(EvaluateEvent(context.events[0], episode7, options).success);
  options.window = 10;
  options.success_point_recall = 0.96;  // first >= 0.96 is 114
  CHECK(EvaluateEvent(context.events[0], episode7, options).delay == 4);
  options.post_window = 1;
  CHECK(EvaluateEvent(context.events[0], episode7, options).post_adds == Approx(1.0));
  options.window = 0;
  CHECK_THROWS(options.Check());
}

}  // namespace
}  // namespace rrbench::metrics
