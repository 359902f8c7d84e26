#include "metrics/recovery_funnel.h"

#include <catch2/catch.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"

namespace rrbench::metrics {
namespace {

// A cloud of 27 points in a 10 cm cube, given a diameter of 1 m so that 0.1 d = 10 cm.
ObjectModel Cube() {
  std::vector<Eigen::Vector3d> points;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) points.emplace_back(0.05 * x, 0.05 * y, 0.05 * z);
    }
  }
  return ObjectModelFromMetres(points, 1.0);
}

const Rigid3d kTruth(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 1.0));

// A logged pose: the ground truth shifted by `dx` metres along x.
nlohmann::json Shifted(double dx) { return {0.0, 0.0, 0.0, dx, 0.0, 1.0}; }

nlohmann::json Hypothesis(double initial_dx, double refined_dx, bool accepted) {
  return {{"region", 0}, {"source", "offline"}, {"similarity", 0.9}, {"initial", Shifted(initial_dx)},
          {"refined", Shifted(refined_dx)}, {"diverged", false}, {"P", 0.9}, {"S", 0.9}, {"accepted", accepted}};
}

nlohmann::json Log(std::array<int, 4> box, const std::vector<nlohmann::json>& hypotheses) {
  nlohmann::json region = {{"box", box}, {"area", 100}, {"source", "search"}, {"similarity", 0.8}, {"selected", true}};
  return {{"regions", {region}}, {"hypotheses", hypotheses}, {"hypotheses_tried", hypotheses.size()}};
}

// tests/data/metrics/README.md, case F. The visible box is [100, 100, 100, 100] everywhere.
struct CaseF {
  GroundTruth truth;
  MatchedResults results;
  std::map<int, ObjectModel> models = {{1, Cube()}};

  CaseF() {
    truth.families = {"alpha", "beta"};
    for (int scene = 1; scene <= 2; ++scene) {
      GtEpisode episode;
      episode.scene_id = scene;
      episode.family = scene == 1 ? "alpha" : "beta";
      episode.info.episode_id = 0;
      episode.info.obj_id = 1;
      for (int im = 0; im < 40; ++im) episode.frames.push_back(GtFrame{im, kTruth, 1.0, {100, 100, 100, 100}});
      truth.episodes.push_back(episode);
    }
    const auto event = [&](int scene, int id, int reappear) {
      GtEvent e;
      e.scene_id = scene;
      e.family = scene == 1 ? "alpha" : "beta";
      e.info.event_id = id;
      e.info.obj_id = 1;
      e.info.reappear_image = reappear;
      truth.events.push_back(e);
    };
    event(1, 0, 10);
    event(1, 1, 20);
    event(2, 0, 30);
    const auto log = [&](int scene, int im, const nlohmann::json& recovery) {
      FrameResult result;
      result.scene_id = scene;
      result.im_id = im;
      result.obj_id = 1;
      result.episode_id = 0;
      result.state = "recovering";
      result.signals = {{"recovery", recovery}};
      results.by_frame[{scene, 0, im}] = result;
    };
    // Event (1, 0): a region off the target (IoU 0.33) whose hypothesis refines to within 0.1 d
    // but is not accepted; then a region on it (IoU 0.6) whose correct start refines off and is
    // accepted.
    log(1, 10, Log({150, 100, 100, 100}, {Hypothesis(1.0, 0.05, false)}));
    log(1, 11, Log({100, 100, 75, 80}, {Hypothesis(0.05, 0.2, true)}));
    // Event (1, 1): no recovery work in its window (image 20 has a result without a log).
    results.by_frame[{1, 0, 20}] = FrameResult{};
    // Event (2, 0): the exact box, a start 0.5 m off refined onto the truth and accepted; a
    // correct start at image 33 is outside the window (30..32).
    log(2, 30, Log({100, 100, 100, 100}, {Hypothesis(0.5, 0.0, true)}));
    log(2, 33, Log({100, 100, 100, 100}, {Hypothesis(0.0, 0.0, true)}));
  }
};

FunnelOptions WindowOf3() {
  FunnelOptions options;
  options.window = 3;
  return options;
}

TEST_CASE("Recovery funnel: the stages each event reaches, known by construction", "[recovery_funnel]") {
  const CaseF data;
  const RecoveryFunnel funnel = ComputeRecoveryFunnel(data.truth, data.models, data.results, WindowOf3(), "r.jsonl");
  REQUIRE(funnel.outcomes.size() == 3);
  const FunnelOutcome& first = funnel.outcomes[0];
  CHECK(first.frames_with_work == 2);
  CHECK(first.hypotheses == 2);
  CHECK(first.region);
  CHECK(first.before);
  CHECK(first.after);
  CHECK_FALSE(first.accepted);
  const FunnelOutcome& second = funnel.outcomes[1];
  CHECK(second.frames_with_work == 0);
  CHECK_FALSE((second.region || second.before || second.after || second.accepted));
  const FunnelOutcome& third = funnel.outcomes[2];
  CHECK(third.frames_with_work == 1);
  CHECK(third.region);
  CHECK_FALSE(third.before);
  CHECK(third.after);
  CHECK(third.accepted);

  CHECK(funnel.all.events == 3);
  CHECK(funnel.all.with_work == 2);
  CHECK(funnel.all.region == 2);
  CHECK(funnel.all.before == 1);
  CHECK(funnel.all.after == 2);
  CHECK(funnel.all.accepted == 1);
  CHECK(funnel.families.at("alpha").events == 2);
  CHECK(funnel.families.at("alpha").accepted == 0);
  CHECK(funnel.families.at("beta").accepted == 1);
  CHECK(FunnelObjects(data.truth, data.results, WindowOf3()) == std::set<int>{1});

  SECTION("a wider window takes in image 33: a correct start in beta") {
    FunnelOptions wide;
    wide.window = 4;
    CHECK(ComputeRecoveryFunnel(data.truth, data.models, data.results, wide, "r.jsonl").families.at("beta").before == 1);
  }
  SECTION("a stricter IoU leaves the first event without a region on the target") {
    FunnelOptions strict = WindowOf3();
    strict.region_iou = 0.7;
    CHECK_FALSE(ComputeRecoveryFunnel(data.truth, data.models, data.results, strict, "r.jsonl").outcomes[0].region);
  }
}

TEST_CASE("Recovery funnel: a malformed log is an error naming the file and the field", "[recovery_funnel]") {
  CaseF data;
  data.results.by_frame[{1, 0, 11}].signals["recovery"]["regions"][0]["box"] = {1, 2, 3};
  try {
    ComputeRecoveryFunnel(data.truth, data.models, data.results, WindowOf3(), "r.jsonl");
    FAIL("no error");
  } catch (const InputError& error) {
    CHECK_THAT(error.what(), Catch::Contains("r.jsonl") && Catch::Contains("regions.box"));
  }
  data.results.by_frame[{1, 0, 11}].signals["recovery"] = Log({1, 1, 1, 1}, std::vector<nlohmann::json>{nlohmann::json{{"initial", {1, 2}}}});
  CHECK_THROWS_AS(ComputeRecoveryFunnel(data.truth, data.models, data.results, WindowOf3(), "r.jsonl"), InputError);
}

TEST_CASE("AddSBelow agrees with ADD-S on random poses, and BoxIou with its definition", "[recovery_funnel]") {
  const ObjectModel cube = Cube();
  Rng rng(7);
  int below = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Rigid3d estimate(AxisAngleRotation(rng.UnitVector(), rng.Uniform(0.0, 0.5)),
                           kTruth.translation + 0.08 * rng.UnitVector());
    const double threshold = rng.Uniform(0.01, 0.15);
    const double adds = AddS(cube.points, kTruth, estimate);
    if (std::abs(adds - threshold) < 1e-9) continue;
    CHECK(AddSBelow(cube.points, kTruth, estimate, threshold) == (adds < threshold));
    below += adds < threshold;
  }
  CHECK(below > 20);
  CHECK(below < 280);
  CHECK(BoxIou({0, 0, 10, 10}, {5, 0, 10, 10}) == Approx(50.0 / 150.0));
  CHECK(BoxIou({0, 0, 10, 10}, {0, 0, 10, 10}) == Approx(1.0));
  CHECK(BoxIou({0, 0, 10, 10}, {20, 0, 10, 10}) == 0.0);
  CHECK(BoxIou({0, 0, 10, 10}, {-1, -1, -1, -1}) == 0.0);
}

}  // namespace
}  // namespace rrbench::metrics
