#include "metrics/aggregation.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "support/temporary_directory.h"

namespace rrbench::metrics {
namespace {

const std::string kData = RRBENCH_TEST_DATA_DIR "/metrics/";

TEST_CASE("Hand-computed aggregation: objects, pooled families, equal-weight MEAN, FPS", "[aggregation]") {
  const std::vector<FrameErrorRecord> records = ReadFrameErrorsCsv(kData + "aggregation_case.csv");
  REQUIRE(records.size() == 8);
  const GroundTruth context = ReadScoringContext(kData + "scoring_context.json");
  const MethodScores scores = ComputeScores("m", records, context.families, context.objects, {}, ScoreOptions{});

  const AccuracyScores& brick = scores.objects.at(1);
  CHECK(brick.frames == 3);  // the frame at visib 0.05 is not evaluated
  CHECK(brick.missing == 1);
  CHECK(brick.add_auc == Approx(100.0 / 3.0));
  CHECK(brick.add_ar == Approx(200.0 / 3.0));
  CHECK(brick.adds_auc == Approx(50.0));
  CHECK(brick.adds_ar == Approx(200.0 / 3.0));
  const AccuracyScores& cracker = scores.objects.at(2);
  CHECK(cracker.add_auc == Approx(25.0));
  CHECK(cracker.add_ar == Approx(50.0));
  CHECK(cracker.adds_auc == Approx(65.0));
  CHECK(cracker.adds_ar == Approx(100.0));

  const AccuracyScores& alpha = scores.family_scores.at("alpha");
  CHECK(alpha.frames == 5);
  CHECK(alpha.add_auc == Approx(30.0));
  CHECK(alpha.add_ar == Approx(60.0));
  CHECK(alpha.adds_auc == Approx(56.0));
  CHECK(alpha.adds_ar == Approx(80.0));
  CHECK(alpha.add_auc_absolute == Approx(68.0));
  const AccuracyScores& beta = scores.family_scores.at("beta");
  CHECK(beta.add_auc == Approx(25.0));
  CHECK(beta.adds_auc == Approx(40.0));

  CHECK(scores.mean.add_auc == Approx(27.5));
  CHECK(scores.mean.add_ar == Approx(55.0));
  CHECK(scores.mean.adds_auc == Approx(48.0));
  CHECK(scores.mean.adds_ar == Approx(65.0));
  CHECK(scores.mean.frames == 7);

  CHECK(scores.family_fps.at("alpha").fps == Approx(5.0 / 0.14));
  CHECK(scores.family_fps.at("beta").fps == Approx(100.0));
  CHECK(scores.mean_fps == Approx((5.0 / 0.14 + 100.0) / 2.0));
}

TEST_CASE("The visibility threshold is an argument and picks the evaluated frames", "[aggregation]") {
  const std::vector<FrameErrorRecord> records = ReadFrameErrorsCsv(kData + "aggregation_case.csv");
  const GroundTruth context = ReadScoringContext(kData + "scoring_context.json");
  ScoreOptions options;
  options.visib_threshold = 0.0;  // every frame, the 0.05 one included
  const MethodScores all = ComputeScores("m", records, context.families, context.objects, {}, options);
  CHECK(all.objects.at(1).frames == 4);
  // ADD/d 0.02, 0.08, inf, 0.01: (0.8 + 0.2 + 0 + 0.9) / 4.
  CHECK(all.objects.at(1).add_auc == Approx(47.5));
  options.visib_threshold = 0.95;  // drops obj 1's frames at 0.5 and 0.9
  const MethodScores strict = ComputeScores("m", records, context.families, context.objects, {}, options);
  CHECK(strict.objects.at(1).frames == 1);
  options.visib_threshold = 1.5;
  CHECK_THROWS(ComputeScores("m", records, context.families, context.objects, {}, options));
}

TEST_CASE("A family without evaluated frames is left out of MEAN, and no timing gives NaN FPS", "[aggregation]") {
  std::vector<FrameErrorRecord> records = ReadFrameErrorsCsv(kData + "aggregation_case.csv");
  for (FrameErrorRecord& record : records) {
    if (record.family == "beta") record.visib_fract = 0.0;
    record.time_s = -1.0;
  }
  const GroundTruth context = ReadScoringContext(kData + "scoring_context.json");
  const MethodScores scores = ComputeScores("m", records, context.families, context.objects, {}, ScoreOptions{});
  CHECK(scores.family_scores.count("beta") == 0);
  CHECK(scores.mean.add_auc == Approx(30.0));
  CHECK(std::isnan(scores.mean_fps));
}

TEST_CASE("Frame errors survive a CSV round trip, infinities included", "[aggregation]") {
  const std::vector<FrameErrorRecord> records = ReadFrameErrorsCsv(kData + "aggregation_case.csv");
  const testing::TemporaryDirectory temporary;
  const std::filesystem::path path = temporary.path() / "frame_errors.csv";
  WriteFrameErrorsCsv(records, path, "signature abc");
  std::string comment;
  const std::vector<FrameErrorRecord> back = ReadFrameErrorsCsv(path, &comment);
  CHECK(comment == "signature abc");
  REQUIRE(back.size() == records.size());
  for (size_t i = 0; i < back.size(); ++i) {
    CHECK(back[i].im_id == records[i].im_id);
    CHECK(back[i].has_estimate == records[i].has_estimate);
    CHECK((back[i].error.add == records[i].error.add));
    CHECK(back[i].error.rotation_error == Approx(records[i].error.rotation_error));
    CHECK(back[i].state == records[i].state);
  }
  CHECK(std::isinf(back[2].error.add));
}

}  // namespace
}  // namespace rrbench::metrics

namespace rrbench::metrics {
namespace {

TEST_CASE("The YCB-Video toolbox AUC is VOCap up to an absolute 0.1 m, whatever the options (case H)",
          "[aggregation]") {
  // ADD-S 20, 50, 150 mm and a frame without an estimate; ADD twice those.
  std::vector<FrameErrorRecord> records(4);
  const double adds[] = {20.0, 50.0, 150.0, std::numeric_limits<double>::infinity()};
  std::vector<const FrameErrorRecord*> frames;
  for (int i = 0; i < 4; ++i) {
    records[i].diameter_mm = 300.0;
    records[i].visib_fract = 1.0;
    records[i].has_estimate = i < 3;
    records[i].error.adds = adds[i];
    records[i].error.add = 2.0 * adds[i];
    frames.push_back(&records[i]);
  }
  const AccuracyScores exact = ScoreFrames(frames, ScoreOptions{});
  CHECK(exact.adds_auc_absolute == Approx(32.5));  // mean(0.8, 0.5, 0, 0)
  CHECK(exact.adds_auc_ycbv == Approx(45.0));      // (20/4 + 30/2 + 50/2) / 100
  CHECK(exact.add_auc_ycbv == Approx(40.0));       // ADD 40, 100 (kept: not above 0.1 m), 300, inf: (40/4 + 60/2) / 100
  ScoreOptions other;
  other.auc_method = AucMethod::kTrapezoid101;
  other.absolute_threshold = 0.2;
  const AccuracyScores changed = ScoreFrames(frames, other);
  CHECK(changed.adds_auc_absolute != Approx(32.5));
  CHECK(changed.adds_auc_ycbv == Approx(45.0));
}

}  // namespace
}  // namespace rrbench::metrics
