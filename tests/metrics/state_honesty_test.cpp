#include "metrics/state_honesty.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "metrics/aggregation.h"

namespace rrbench::metrics {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

struct Image {
  double visib_fract;
  double adds;  // in diameters; inf without an estimate
  const char* state;
};

std::vector<FrameErrorRecord> Episode(const std::string& family, int scene_id, const std::vector<Image>& images) {
  std::vector<FrameErrorRecord> records;
  for (size_t i = 0; i < images.size(); ++i) {
    FrameErrorRecord record;
    record.scene_id = scene_id;
    record.im_id = static_cast<int>(i);
    record.obj_id = scene_id;
    record.family = family;
    record.diameter_mm = 1.0;  // distances below are in diameters
    record.visib_fract = images[i].visib_fract;
    record.has_estimate = std::isfinite(images[i].adds);
    record.error.adds = record.error.add = images[i].adds;
    record.state = images[i].state;
    records.push_back(record);
  }
  return records;
}

// tests/data/metrics/README.md, case E (docs/metrics.md, "State honesty").
std::vector<Image> CaseE(bool with_states) {
  std::vector<Image> images = {
      {1.0, 0.01, "initialised"},  // 0 correct, confident
      {1.0, 0.02, "tracking"},     // 1 correct, confident
      {1.0, 0.5, "tracking"},      // 2 wrong, confident: bad stretch A starts
      {1.0, 0.6, "correcting"},    // 3 wrong, confident
      {1.0, 0.7, "lost"},          // 4 wrong, lost: A detected after 2 frames
      {0.05, kInf, "lost"},        // 5 absent, no pose (lost)
      {0.0, 0.3, "tracking"},      // 6 absent, confident: a ghost
      {1.0, 0.05, "recovering"},   // 7 correct, declared lost: A ends; a false loss
      {1.0, 0.03, "tracking"},     // 8 correct, confident
      {0.0, 0.4, "tracking"},      // 9 absent, confident: stretch B starts
      {1.0, 0.2, "tracking"},      // 10 wrong, confident: B never detected
  };
  if (!with_states) {
    for (Image& image : images) image.state = "";
  }
  return images;
}

std::vector<const FrameErrorRecord*> Pointers(const std::vector<FrameErrorRecord>& records) {
  std::vector<const FrameErrorRecord*> pointers;
  for (const FrameErrorRecord& record : records) pointers.push_back(&record);
  return pointers;
}

TEST_CASE("State honesty: cells, rates and detection delay known by construction", "[state_honesty]") {
  const std::vector<FrameErrorRecord> records = Episode("alpha", 1, CaseE(true));
  const StateHonesty h = ScoreStateHonesty({Pointers(records)}, 0.1, 0.1);
  CHECK(h.frames == 11);
  CHECK(h.correct_confident == 3);
  CHECK(h.correct_lost == 1);
  CHECK(h.wrong_confident == 3);
  CHECK(h.wrong_lost == 1);
  CHECK(h.absent_confident == 2);
  CHECK(h.absent_lost == 1);
  CHECK(h.silent_failure_rate == Approx(75.0));
  CHECK(h.ghost_rate == Approx(200.0 / 3.0));
  CHECK(h.false_loss_rate == Approx(25.0));
  CHECK(h.stretches == 2);
  CHECK(h.detected_stretches == 1);
  CHECK(h.median_detection_delay == Approx(2.0));
}

TEST_CASE("State honesty without states (a BOP CSV): every pose counts as confident", "[state_honesty]") {
  const std::vector<FrameErrorRecord> records = Episode("alpha", 1, CaseE(false));
  const StateHonesty h = ScoreStateHonesty({Pointers(records)}, 0.1, 0.1);
  CHECK(h.correct_confident == 4);
  CHECK(h.correct_lost == 0);
  CHECK(h.wrong_confident == 4);
  CHECK(h.wrong_lost == 0);
  CHECK(h.absent_confident == 2);
  CHECK(h.absent_lost == 1);  // image 5 has no pose
  CHECK(h.silent_failure_rate == Approx(100.0));
  CHECK(h.false_loss_rate == Approx(0.0));
  // Stretch A (images 2..6) is "detected" only where the method gave no pose (image 5).
  CHECK(h.detected_stretches == 1);
  CHECK(h.median_detection_delay == Approx(3.0));
}

TEST_CASE("State honesty per family and its equal-weight MEAN through ComputeScores", "[state_honesty]") {
  std::vector<FrameErrorRecord> records = Episode("alpha", 1, CaseE(true));
  // beta: correct, wrong (lost at once: delay 0), wrong and confident, correct.
  const std::vector<FrameErrorRecord> beta =
      Episode("beta", 2, {{1.0, 0.0, "initialised"}, {1.0, 0.5, "lost"}, {1.0, 0.5, "tracking"}, {1.0, 0.01, "tracking"}});
  records.insert(records.end(), beta.begin(), beta.end());
  const std::map<int, ObjectInfo> objects = {{1, {"a", "alpha"}}, {2, {"b", "beta"}}};
  const MethodScores scores = ComputeScores("m", records, {"alpha", "beta"}, objects, {}, ScoreOptions{});
  REQUIRE(scores.family_honesty.size() == 2);
  const StateHonesty& b = scores.family_honesty.at("beta");
  CHECK(b.silent_failure_rate == Approx(50.0));
  CHECK(std::isnan(b.ghost_rate));
  CHECK(b.false_loss_rate == Approx(0.0));
  CHECK(b.median_detection_delay == Approx(0.0));
  const StateHonesty& mean = scores.mean_honesty;
  CHECK(mean.frames == 15);
  CHECK(mean.wrong_confident == 4);
  CHECK(mean.silent_failure_rate == Approx(62.5));
  CHECK(mean.ghost_rate == Approx(200.0 / 3.0));  // beta has no absent frame
  CHECK(mean.false_loss_rate == Approx(12.5));
  CHECK(mean.median_detection_delay == Approx(1.0));
  CHECK(mean.stretches == 3);
  CHECK(mean.detected_stretches == 2);
}

}  // namespace
}  // namespace rrbench::metrics
