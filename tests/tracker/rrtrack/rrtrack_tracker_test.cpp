#include "tracker/rrtrack/rrtrack_tracker.h"

#include <catch2/catch.hpp>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "dataset/core/surface_sampling.h"
#include "tracker/synthetic_scene.h"
#include "tracker/test_sequences.h"
#include "tracker/factory/tracker_factory.h"

namespace rrbench {
namespace {

nlohmann::json SmallConfig(const std::string& type) {
  return {{"type", type}, {"viewpoint_model", {{"n_divides", 2}, {"image_size", 128}}}};
}

using testing::AddS;
using testing::Sequence;
using testing::VanishAndReappear;

/// Tracks `frames` frames of slow motion with rrtrack under `config`; every frame must keep a
/// pose within 5 mm in a tracking state with P > 0.8, then passes `check`.
void FollowSlowMotion(const nlohmann::json& config, int frames,
                      const std::function<void(const TrackResult&)>& check) {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const Sequence sequence = VanishAndReappear(asset, frames, 0, 0);
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const TrackerFactory factory(config, "test");
  const testing::TestView& first = sequence.views.front();
  std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
  CHECK(tracker->name() == "rrtrack");
  for (size_t i = 1; i < sequence.views.size(); ++i) {
    const TrackResult result = tracker->Track(sequence.views[i].frame);
    INFO("frame " << i << " signals " << result.signals.dump());
    REQUIRE(result.cam_from_obj.has_value());
    CHECK((result.state == TrackState::kTracking || result.state == TrackState::kCorrecting));
    CHECK((result.cam_from_obj->translation - sequence.views[i].cam_from_obj.translation).norm() < 0.005);
    CHECK(result.signals.at("P").get<double>() > 0.8);
    check(result);
  }
}

TEST_CASE("rrtrack follows slow motion with high mask agreement", "[rrtrack]") {
  FollowSlowMotion(SmallConfig("rrtrack"), 12, [](const TrackResult& result) {
    CHECK(result.signals.at("S").get<double>() > 0.8);
    CHECK(result.module_ms.count("segment") == 1);
  });
}

TEST_CASE("rrtrack with the box backbone follows slow motion, its box tracker timed", "[rrtrack]") {
  nlohmann::json config = SmallConfig("rrtrack");
  config["backbone"] = "box";
  FollowSlowMotion(config, 10, [](const TrackResult& result) { CHECK(result.module_ms.count("box_tracker") == 1); });
}

TEST_CASE("rrtrack reports the loss and recovers after the object comes back, poseonly does not",
          "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const int before = 8, absent = 6, after = 10;
  // It comes back turned by 40 degrees and 14 cm (about 160 px) from where it left: outside the
  // refiner's basin, so only a search finds it.
  const Sequence sequence = VanishAndReappear(asset, before, absent, after, 40.0, Eigen::Vector3d(0.12, -0.06, 0.5));
  const std::vector<Eigen::Vector3d> points = SampleSurface(asset.mesh, 300, 3).points;
  const double threshold = 0.1 * asset.info.diameter;
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();

  auto run = [&](const std::string& type, int& lost_frames, int& recovered_at) {
    const TrackerFactory factory(SmallConfig(type), "test");
    std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
    lost_frames = 0;
    recovered_at = -1;
    const int reappear = before + 1 + absent;
    for (size_t i = 1; i < sequence.views.size(); ++i) {
      const TrackResult result = tracker->Track(sequence.views[i].frame);
      if (!sequence.visible[i]) {
        lost_frames += result.state == TrackState::kLost || result.state == TrackState::kRecovering;
        continue;
      }
      const bool correct = result.cam_from_obj &&
                           AddS(points, *result.cam_from_obj, sequence.views[i].cam_from_obj) < threshold;
      if (static_cast<int>(i) >= reappear && correct && recovered_at < 0) recovered_at = static_cast<int>(i) - reappear;
    }
  };
  int rr_lost = 0, rr_recovered = -1;
  run("rrtrack", rr_lost, rr_recovered);
  INFO("rrtrack: lost or recovering in " << rr_lost << " of " << absent << " absent frames, recovered after "
                                         << rr_recovered << " frames");
  // The loss verdict is confirmed on the loss_confirm_frames-th absent frame.
  const int confirm = RRTrackOptions().loss_confirm_frames;
  CHECK(rr_lost == absent - (confirm - 1));
  CHECK(rr_recovered >= 0);
  CHECK(rr_recovered <= 3);

  int po_lost = 0, po_recovered = -1;
  run("poseonly", po_lost, po_recovered);
  CHECK(po_lost == 0);
  CHECK(po_recovered == -1);
}

TEST_CASE("rrtrack's detector and depth proposals find the object where it reappears, and its pose is accepted",
          "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const int before = 8, absent = 4, after = 6;
  // The same aspect as before the loss, 10 cm away in the image: the detector's first view holds
  // it, and the local hypothesis around the last pose does not reach it (at 6 cm it does, since
  // the refiner weighs depth by its noise at range, and its pose is accepted first).
  const Sequence sequence = VanishAndReappear(asset, before, absent, after, 0.0, Eigen::Vector3d(0.09, -0.04, 0.5));
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();
  // Each search alone (the segmenter's blob search when neither runs): its regions reach the
  // target and the accepted pose comes from them.
  for (const std::string search : {"detect", "depth", "search"}) {
    INFO("search " << search);
    nlohmann::json config = SmallConfig("rrtrack");
    config["use_detector"] = search == "detect";
    config["use_depth_proposals"] = search == "depth";
    const TrackerFactory factory(config, "test");
    std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
    std::string accepted_source;
    bool found_on_target = false;
    for (size_t i = 1; i < sequence.views.size(); ++i) {
      const TrackResult result = tracker->Track(sequence.views[i].frame);
      if (!sequence.visible[i] || !result.signals.contains("recovery")) continue;
      const cv::Rect truth = cv::boundingRect(sequence.views[i].visible_mask);
      for (const nlohmann::json& region : result.signals["recovery"]["regions"]) {
        if (region["source"] != search) continue;
        const cv::Rect box(region["box"][0], region["box"][1], region["box"][2], region["box"][3]);
        if ((box & truth).area() > 0.5 * (box | truth).area()) found_on_target = true;
      }
      for (const nlohmann::json& hypothesis : result.signals["recovery"]["hypotheses"]) {
        // The source of the region the accepted hypothesis was made for.
        if (hypothesis["accepted"]) accepted_source = result.signals["recovery"]["regions"][hypothesis["region"].get<int>()]["source"];
      }
    }
    CHECK(found_on_target);
    INFO("accepted from a region of source " << accepted_source);
    CHECK(accepted_source == search);
  }
}

/// A logged pose, [rotation vector, translation in metres], as a rigid transform.
Rigid3d LoggedPose(const nlohmann::json& logged) {
  const Eigen::Vector3d rotation_vector(logged[0].get<double>(), logged[1].get<double>(), logged[2].get<double>());
  const double angle = rotation_vector.norm();
  const Eigen::Matrix3d rotation =
      angle > 0.0 ? Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  return Rigid3d(rotation, Eigen::Vector3d(logged[3].get<double>(), logged[4].get<double>(), logged[5].get<double>()));
}

TEST_CASE("rrtrack turns its best recovery hypotheses about a square section's axis, and only there", "[rrtrack]") {
  // The cylinder's section across z is square (0.07 x 0.07); the textured box has no two equal extents.
  for (const int index : {1, 3}) {
    const testing::TestAsset asset = testing::ProceduralAssets()[index];
    INFO(asset.name);
    const Sequence sequence = VanishAndReappear(asset, 8, 3, 3, 0.0, Eigen::Vector3d(0.09, -0.04, 0.5));
    const ObjectModel object{asset.mesh, asset.info, asset.name};
    const testing::TestView& first = sequence.views.front();
    nlohmann::json config = SmallConfig("rrtrack");
    config["turn_hypotheses"] = 1;
    const TrackerFactory factory(config, "test");
    std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
    const Eigen::Vector3d centre_in_obj = asset.info.min + 0.5 * asset.info.size;
    int recovering = 0, turned = 0;
    for (size_t i = 1; i < sequence.views.size(); ++i) {
      const TrackResult result = tracker->Track(sequence.views[i].frame);
      if (!result.signals.contains("recovery")) continue;
      const nlohmann::json& hypotheses = result.signals["recovery"]["hypotheses"];
      int ranked = 0, in_frame = 0;
      for (const nlohmann::json& hypothesis : hypotheses) ranked += !hypothesis["diverged"].get<bool>();
      for (const nlohmann::json& hypothesis : hypotheses) {
        if (hypothesis["source"] != "turned") continue;
        ++in_frame;
        // A quarter, half or three-quarter turn about the model's z through its box centre.
        const Rigid3d parent = LoggedPose(hypothesis["initial"]), turn = LoggedPose(hypothesis["refined"]);
        const Eigen::Matrix3d relative = parent.rotation.transpose() * turn.rotation;
        CHECK((relative * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm() < 1e-3);
        const double angle = std::atan2(relative(1, 0), relative(0, 0)) * 180.0 / M_PI;
        const double quarters = std::abs(angle) / 90.0;
        CHECK(std::abs(quarters - std::round(quarters)) < 1e-3);
        CHECK(std::round(quarters) >= 1.0);
        CHECK((parent * centre_in_obj - turn * centre_in_obj).norm() < 1e-4);
      }
      if (ranked > in_frame) {
        ++recovering;
        CHECK(in_frame == (index == 1 ? 3 : 0));
      }
      turned += in_frame;
    }
    CHECK(recovering > 0);
    CHECK((turned > 0) == (index == 1));
  }
  CHECK_THROWS_AS(RRTrackOptions::FromJson({{"turn_hypotheses", -1}}, "cfg.json"), InputError);
  CHECK_THROWS_AS(RRTrackOptions::FromJson({{"turn_extent_tolerance", 1.0}}, "cfg.json"), InputError);
}

TEST_CASE("rrtrack refines recovery hypotheses coarsely and finishes only the best ranked", "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];  // no turns
  const Sequence sequence = VanishAndReappear(asset, 8, 3, 3, 0.0, Eigen::Vector3d(0.09, -0.04, 0.5));
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();
  const PoseRefinerOptions refiner;
  const int levels = static_cast<int>(refiner.region_scales.size()), full = refiner.max_final_iterations;
  for (const int finish : {0, 2}) {
    INFO("finish_hypotheses " << finish);
    nlohmann::json config = SmallConfig("rrtrack");
    config["recovery_final_iterations"] = 1;
    config["finish_hypotheses"] = finish;
    // Every refinement runs its whole budget, so the iterations tell which were finished.
    config["refiner"] = {{"converged_rotation", 1e-15}, {"converged_translation", 1e-15}, {"converged_region_px", 1e-15}};
    const TrackerFactory factory(config, "test");
    std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
    int recovering = 0, finished = 0;
    for (size_t i = 1; i < sequence.views.size(); ++i) {
      const TrackResult result = tracker->Track(sequence.views[i].frame);
      if (!result.signals.contains("recovery")) continue;
      const nlohmann::json& recovery = result.signals["recovery"];
      REQUIRE(recovery["hypotheses_tried"] == recovery["hypotheses"].size());
      int in_frame = 0;
      for (const nlohmann::json& hypothesis : recovery["hypotheses"]) {
        const int iterations = hypothesis["iterations"];
        INFO("frame " << i << ": " << hypothesis.dump());
        CHECK(iterations <= levels + full);
        in_frame += iterations > levels + 1;
      }
      CHECK(in_frame <= finish);
      finished += in_frame;
      ++recovering;
    }
    CHECK(recovering > 0);
    CHECK((finished > 0) == (finish > 0));
  }
  CHECK_THROWS_AS(RRTrackOptions::FromJson({{"recovery_final_iterations", -2}}, "cfg.json"), InputError);
  CHECK_THROWS_AS(RRTrackOptions::FromJson({{"finish_hypotheses", -1}}, "cfg.json"), InputError);
}

TEST_CASE("rrtrack accepts a weak recovery candidate only once weak_confirm_frames frames agree on it", "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const int before = 8, absent = 4, after = 8;
  const Sequence sequence = VanishAndReappear(asset, before, absent, after, 0.0, Eigen::Vector3d(0.09, -0.04, 0.5));
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();
  // No hypothesis reaches the acceptance score and consensus is off, so only the weak path can
  // recover.
  for (const double weak_score : {0.0, 0.01}) {
    INFO("weak_accept_min_score " << weak_score);
    nlohmann::json config = SmallConfig("rrtrack");
    config["accept_min_score"] = 0.999999;
    config["consensus_supporters"] = 0;
    config["weak_accept_min_score"] = weak_score;
    config["weak_confirm_frames"] = 3;
    const TrackerFactory factory(config, "test");
    std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
    int recovered_at = -1;
    for (size_t i = 1; i < sequence.views.size() && recovered_at < 0; ++i) {
      const TrackResult result = tracker->Track(sequence.views[i].frame);
      if (result.state != TrackState::kRecovering || !result.signals.at("accepted").get<bool>()) continue;
      recovered_at = static_cast<int>(i);
      INFO("signals " << result.signals.dump());
      CHECK(result.signals.value("weak", false));
      CHECK(result.signals.at("weak_confirmations").get<int>() >= 3);
      CHECK(result.cam_from_obj.has_value());
    }
    if (weak_score == 0.0) {
      CHECK(recovered_at == -1);
    } else {
      // Three agreeing frames after the reappearance at the earliest.
      CHECK(recovered_at >= before + 1 + absent + 2);
    }
  }
}

TEST_CASE("rrtrack accepts a recovery hypothesis by consensus only when enough others refine onto its pose",
          "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const int before = 8, absent = 4, after = 8;
  const Sequence sequence = VanishAndReappear(asset, before, absent, after, 0.0, Eigen::Vector3d(0.09, -0.04, 0.5));
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();
  // No hypothesis reaches the acceptance score and the weak path is off: only consensus recovers.
  for (const int supporters : {0, 2, 1000}) {
    INFO("consensus_supporters " << supporters);
    nlohmann::json config = SmallConfig("rrtrack");
    config["accept_min_score"] = 0.999999;
    config["weak_accept_min_score"] = 0.0;
    config["consensus_supporters"] = supporters;
    config["consensus_min_score"] = 0.01;
    const TrackerFactory factory(config, "test");
    std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
    int recovered_at = -1, logged_supporters = 0;
    for (size_t i = 1; i < sequence.views.size() && recovered_at < 0; ++i) {
      const TrackResult result = tracker->Track(sequence.views[i].frame);
      if (!result.signals.contains("recovery")) continue;
      for (const nlohmann::json& hypothesis : result.signals["recovery"]["hypotheses"]) {
        CHECK(hypothesis.contains("supporters") == (supporters > 0));
        logged_supporters += hypothesis.value("supporters", 0);
        if (!hypothesis["accepted"]) continue;
        INFO("frame " << i << ": " << hypothesis.dump());
        CHECK(hypothesis["supporters"].get<int>() >= supporters);
      }
      if (result.state != TrackState::kRecovering || !result.signals.at("accepted").get<bool>()) continue;
      recovered_at = static_cast<int>(i);
      INFO("signals " << result.signals.dump());
      CHECK(result.signals.value("consensus", false));
      REQUIRE(result.cam_from_obj.has_value());
      CHECK((result.cam_from_obj->translation - sequence.views[i].cam_from_obj.translation).norm() < 0.01);
    }
    if (supporters == 2) {
      CHECK(logged_supporters > 0);
      CHECK(recovered_at > before);
    } else {
      CHECK(recovered_at == -1);
    }
  }
  CHECK_THROWS_AS(RRTrackOptions::FromJson({{"consensus_supporters", -1}}, "cfg.json"), InputError);
  CHECK_THROWS_AS(RRTrackOptions::FromJson({{"consensus_min_score", 1.5}}, "cfg.json"), InputError);
}

TEST_CASE("rrtrack's identity cue is high for the target's own colours and its bound gates recovery", "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const int before = 8, absent = 4, after = 6;
  const Sequence sequence = VanishAndReappear(asset, before, absent, after, 0.0, Eigen::Vector3d(0.09, -0.04, 0.5));
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();
  for (const double bound : {0.0, 1.0}) {
    INFO("accept_min_identity " << bound);
    nlohmann::json config = SmallConfig("rrtrack");
    config["accept_min_identity"] = bound;
    config["consensus_min_identity"] = bound;  // consensus has its own bound
    const TrackerFactory factory(config, "test");
    std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
    double accepted_identity = -1.0;
    for (size_t i = 1; i < sequence.views.size(); ++i) {
      const TrackResult result = tracker->Track(sequence.views[i].frame);
      if (!result.signals.contains("recovery")) continue;
      for (const nlohmann::json& hypothesis : result.signals["recovery"]["hypotheses"]) {
        if (hypothesis["accepted"]) accepted_identity = hypothesis["identity"].get<double>();
      }
    }
    if (bound == 0.0) {
      CHECK(accepted_identity >= 0.8);  // the same object under the same light
    } else {
      CHECK(accepted_identity == -1.0);  // nothing reaches a similarity of 1 after rendering
    }
  }
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"accept_min_identity", 1.5}}, "config.json"),
                    Catch::Contains("accept_min_identity"));
}

/// rrtrack under `config` initialised on slow motion, its first tracked frame and that frame's
/// true pose (the loss rules' tests).
std::pair<TrackResult, Rigid3d> FirstTrackedFrame(const nlohmann::json& config) {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const Sequence sequence = VanishAndReappear(asset, 2, 0, 0);
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();
  const TrackerFactory factory(config, "test");
  std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
  return {tracker->Track(sequence.views[1].frame), sequence.views[1].cam_from_obj};
}

TEST_CASE("rrtrack declares a pose lost when the ranker scores it below lost_below_score", "[rrtrack]") {
  // The default bound lets the correct poses of slow motion through (the test above); a bound
  // above any score the ranker gives declares the first frame lost, and says why.
  for (const double bound : {0.0, 0.999999}) {
    nlohmann::json config = SmallConfig("rrtrack");
    config["lost_below_score"] = bound;
    config["loss_confirm_frames"] = 1;  // at once (the next test: after several frames)
    const TrackResult result = FirstTrackedFrame(config).first;
    INFO("bound " << bound << " score " << result.score << " signals " << result.signals.dump());
    CHECK(result.signals.at("implausible").get<bool>() == (bound > 0.0));
    CHECK((result.state == TrackState::kLost) == (bound > 0.0));
  }
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"lost_below_score", 1.0}}, "config.json"),
                    Catch::Contains("lost_below_score"));
}

TEST_CASE("rrtrack declares a loss verdict only after loss_confirm_frames consecutive frames", "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const Sequence sequence = VanishAndReappear(asset, 3, 0, 0);
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  const testing::TestView& first = sequence.views.front();
  nlohmann::json config = SmallConfig("rrtrack");
  config["lost_below_score"] = 0.999999;  // every frame gets the verdict
  config["loss_confirm_frames"] = 3;
  const TrackerFactory factory(config, "test");
  std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
  for (int i = 1; i <= 3; ++i) {
    const TrackResult result = tracker->Track(sequence.views[i].frame);
    INFO("frame " << i << " signals " << result.signals.dump());
    CHECK(result.cam_from_obj.has_value());
    if (i < 3) {
      CHECK(result.state != TrackState::kLost);
      CHECK(result.signals.at("loss_pending").get<bool>());
    } else {
      CHECK(result.state == TrackState::kLost);
      CHECK_FALSE(result.signals.at("loss_pending").get<bool>());
    }
  }
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"loss_confirm_frames", 0}}, "config.json"),
                    Catch::Contains("loss_confirm_frames"));
}

TEST_CASE("rrtrack keeps a pose below the precision floor while the ranker vouches for it", "[rrtrack]") {
  // A floor no mask reaches (the statistics never warm up) puts every frame below it; the
  // paper's rule (bound 1) declares the loss, the ranker's vouching (bound 0.3) keeps the pose.
  for (const double bound : {1.0, 0.3}) {
    nlohmann::json config = SmallConfig("rrtrack");
    config["precision_floor"] = {{"default_value", 0.999}, {"max_value", 0.999}};
    config["statistics_warmup"] = 1000;
    config["loss_confirm_frames"] = 1;
    config["floor_loss_below_score"] = bound;
    const auto [result, truth] = FirstTrackedFrame(config);
    INFO("bound " << bound << " score " << result.score << " signals " << result.signals.dump());
    REQUIRE(result.cam_from_obj.has_value());
    CHECK((result.cam_from_obj->translation - truth.translation).norm() < 0.005);
    CHECK(result.signals.at("below_floor").get<bool>());
    CHECK(result.score >= 0.3);
    CHECK((result.state == TrackState::kLost) == (bound == 1.0));
  }
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"floor_loss_below_score", 0.0}}, "config.json"),
                    Catch::Contains("floor_loss_below_score"));
}

TEST_CASE("rrtrack without recovery never leaves local tracking", "[rrtrack]") {
  const testing::TestAsset asset = testing::ProceduralAssets()[3];
  const Sequence sequence = VanishAndReappear(asset, 3, 4, 2);
  const ObjectModel object{asset.mesh, asset.info, asset.name};
  nlohmann::json config = SmallConfig("rrtrack");
  config["use_recovery"] = false;
  const TrackerFactory factory(config, "test");
  const testing::TestView& first = sequence.views.front();
  std::unique_ptr<Tracker> tracker = factory.Make(object, {first.frame, first.cam_from_obj, first.visible_mask});
  for (size_t i = 1; i < sequence.views.size(); ++i) {
    const TrackResult result = tracker->Track(sequence.views[i].frame);
    CHECK(result.cam_from_obj.has_value());
    CHECK((result.state == TrackState::kTracking || result.state == TrackState::kCorrecting));
  }
}

TEST_CASE("RRTrackOptions rejects unknown keys and bad values, and round-trips", "[rrtrack]") {
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"use_recover", true}}, "config.json"),
                    Catch::Contains("use_recover"));
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"retrieval_k", 0}}, "config.json"), Catch::Contains("retrieval_k"));
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"backbone", "ostrack"}}, "config.json"),
                    Catch::Contains("backbone") && Catch::Contains("ostrack"));
  CHECK_THROWS_WITH(RRTrackOptions::FromJson({{"precision_track", {{"k", -1}}}}, "config.json"),
                    Catch::Contains("precision_track"));
  const RRTrackOptions options = RRTrackOptions::FromJson({{"use_snap", false}}, "config.json");
  CHECK_FALSE(options.use_snap);
  CHECK(RRTrackOptions::FromJson(options.ToJson(), "round trip").ToJson() == options.ToJson());
  const TrackerFactory factory({{"type", "rrtrack"}}, "config.json");
  CHECK(factory.resolved_config().at("type") == "rrtrack");
  CHECK(factory.resolved_config().contains("segmenter"));
}

}  // namespace
}  // namespace rrbench
