#include "dataset/bop/motion_profile.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "dataset/core/input_error.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

TEST_CASE("Distributions are nearest-rank percentiles", "[motion_profile]") {
  std::vector<double> values;
  for (int i = 10; i >= 1; --i) values.push_back(i);  // 1..10, unsorted
  const Distribution distribution = Distribution::Of(values);
  CHECK(distribution.count == 10);
  CHECK(distribution.p10 == 1.0);
  CHECK(distribution.median == 5.0);
  CHECK(distribution.p90 == 9.0);
  CHECK(distribution.max == 10.0);
  CHECK(Distribution::Of({}).count == 0);
  CHECK(Distribution::Of({}).max == 0.0);
  const Distribution single = Distribution::Of({3.5});
  CHECK((single.p10 == 3.5 && single.median == 3.5 && single.max == 3.5));
}

// A scene where instance 1 turns 2 degrees and moves 1 cm per frame in the camera and its
// visible box moves 3 px right and 4 px down per frame, except that image 5 has it hidden.
BopScene MovingScene() {
  BopScene scene;
  for (int image = 0; image < 10; ++image) {
    GtPose still, moving;
    still.obj_id = 1;
    still.cam_from_obj = Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1));
    moving.obj_id = 2;
    moving.cam_from_obj = Rigid3d(AxisAngleRotation(Eigen::Vector3d(1, 1, 0).normalized(), 2.0 * M_PI / 180.0 * image),
                                  Eigen::Vector3d(0.01 * image, 0, 2));
    scene.gt[image] = {still, moving};
    GtInfo still_info, moving_info;
    still_info.bbox_visib = {100, 100, 20, 20};
    still_info.px_count_visib = 400;
    still_info.visib_fract = 1.0;
    if (image != 5) {
      moving_info.bbox_visib = {10 + 3 * image, 20 + 4 * image, 40, 10};
      moving_info.px_count_visib = 300;
      moving_info.visib_fract = 0.5;
    }
    scene.gt_info[image] = {still_info, moving_info};
  }
  return scene;
}

nlohmann::ordered_json MovingSceneProfile() {
  EpisodeInfo episode;
  episode.gt_index = 1;
  episode.first_image = 2;
  episode.last_image = 9;
  return EpisodeMotion(MovingScene(), episode).Profile().ToJson();
}

TEST_CASE("An episode's motion is measured in the camera between consecutive images", "[motion_profile]") {
  const BopScene scene = MovingScene();
  EpisodeInfo episode;
  episode.gt_index = 1;
  episode.first_image = 2;
  episode.last_image = 9;
  const MotionSamples samples = EpisodeMotion(scene, episode);
  REQUIRE(samples.rotation_deg.size() == 7);
  for (double rotation : samples.rotation_deg) CHECK(rotation == Approx(2.0));
  for (double translation : samples.translation_m) CHECK(translation == Approx(0.01));
  // Pairs 2-3, 3-4, 6-7, 7-8, 8-9: image 5 has nothing visible.
  REQUIRE(samples.image_motion_px.size() == 5);
  for (double motion : samples.image_motion_px) CHECK(motion == Approx(5.0));
  REQUIRE(samples.box_px.size() == 7);
  CHECK(samples.box_px[0] == Approx(20.0));
  REQUIRE(samples.visib_fract.size() == 8);
  const MotionProfile profile = samples.Profile();
  CHECK(profile.visib_fract.p10 == 0.0);
  CHECK(profile.visib_fract.median == 0.5);
  // The profile round-trips through JSON.
  const MotionProfile again = MotionProfile::FromJson(profile.ToJson());
  CHECK(again.image_motion_px.median == profile.image_motion_px.median);
  CHECK(again.rotation_deg.count == 7);

  episode.gt_index = 0;
  const MotionProfile still = EpisodeMotion(scene, episode).Profile();
  CHECK(still.rotation_deg.max == Approx(0.0).margin(1e-6));
  CHECK(still.image_motion_px.max == 0.0);
}

// Issue 16 (docs/fuzzing.md): the profiles stored in benchmark.json were printed (`rrbench run`)
// without a check, so a profile with a member missing or of another type ended in an nlohmann
// exception (or undefined behaviour: const operator[] of a missing key) instead of an InputError.
TEST_CASE("Stored motion profiles of benchmark.json are checked before they are printed", "[motion_profile]") {
  testing::TemporaryDirectory bench;
  const nlohmann::ordered_json profile = MovingSceneProfile();
  nlohmann::ordered_json episode = profile;
  episode["scene_id"] = 1;
  episode["episode_id"] = 0;
  episode["obj_id"] = 2;
  nlohmann::ordered_json stored = profile;
  stored["episodes"] = nlohmann::ordered_json::array({episode});
  nlohmann::ordered_json document = {
      {"format_version", 1}, {"preset", "p"}, {"seed", 1}, {"generator_version", "0"},
      {"families", {{{"name", "franka"}, {"scene_ids", {1}}, {"obj_ids", {2}}, {"videos", 1}, {"episodes", 1},
                     {"events", 0}, {"motion_profile", stored}}}}};
  auto write = [&](const nlohmann::ordered_json& value) { std::ofstream(bench / "benchmark.json") << value.dump(); };
  auto print = [&] { return MotionProfilesToMarkdown(BenchmarkMotionProfiles(bench.path(), ReadBenchmarkInfo(bench.path()))); };
  write(document);
  CHECK_THAT(print(), Catch::Contains("| franka | 2.0 / 2.0 / 2.0 |") && Catch::Contains("| franka 1 obj 2 |"));

  auto broken = [&](const std::string& expected, auto&& edit) {
    nlohmann::ordered_json copy = document;
    edit(copy["families"][0]["motion_profile"]);
    write(copy);
    try {
      print();
      FAIL("expected an InputError");
    } catch (const InputError& error) {
      CHECK_THAT(error.what(), Catch::Contains("benchmark.json") && Catch::Contains(expected));
    }
  };
  broken("families[0].motion_profile.rotation_deg: expected this key", [](auto& p) { p.erase("rotation_deg"); });
  broken("families[0].motion_profile.box_px.p10: expected a number", [](auto& p) { p["box_px"]["p10"] = "x"; });
  broken("families[0].motion_profile.visib_fract.count: expected a count", [](auto& p) { p["visib_fract"]["count"] = -1; });
  broken("families[0].motion_profile.episodes: expected this key", [](auto& p) { p.erase("episodes"); });
  broken("families[0].motion_profile.episodes[0].scene_id: expected an integer", [](auto& p) { p["episodes"][0]["scene_id"] = 1.5; });
  broken("families[0].motion_profile.episodes[0].translation_m: expected an object",
         [](auto& p) { p["episodes"][0]["translation_m"] = 3; });
  broken("families[0].motion_profile: expected an object", [](auto& p) { p = 7; });
}

}  // namespace
}  // namespace rrbench
