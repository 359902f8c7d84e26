#include "metrics/results_loading.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "metrics/frame_errors.h"
#include "support/temporary_directory.h"

namespace rrbench::metrics {
namespace {

namespace fs = std::filesystem;


Rigid3d Pose(double x) { return Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, 1)); }

// Scene 1: episode 0 tracks obj 1 on images 0..4, episode 1 tracks obj 2 on images 0..4.
GroundTruth SmallTruth() {
  GroundTruth truth;
  truth.families = {"franka"};
  truth.objects = {{1, {"brick", "franka"}}, {2, {"cracker", "franka"}}};
  for (int obj_id : {1, 2}) {
    GtEpisode episode;
    episode.scene_id = 1;
    episode.family = "franka";
    episode.info.episode_id = obj_id - 1;
    episode.info.obj_id = obj_id;
    episode.info.gt_index = obj_id - 1;
    episode.info.first_image = 0;
    episode.info.last_image = 4;
    for (int im = 0; im <= 4; ++im) episode.frames.push_back(GtFrame{im, Pose(0.0), 1.0});
    truth.episodes.push_back(episode);
  }
  return truth;
}

FrameResult Result(int im_id, int obj_id, const Rigid3d& pose) {
  FrameResult result;
  result.scene_id = 1;
  result.im_id = im_id;
  result.obj_id = obj_id;
  result.cam_from_obj = pose;
  result.time_s = 0.01;
  return result;
}

TEST_CASE("Results are matched to episode images by scene, object and image", "[results]") {
  const GroundTruth truth = SmallTruth();
  std::vector<FrameResult> results = {Result(0, 1, Pose(0.0)), Result(1, 1, Pose(0.01)), Result(0, 2, Pose(0.0)),
                                      Result(9, 1, Pose(0.0))};  // image 9 is outside the episode
  const MatchedResults matched = MatchResults(results, truth, "r.csv");
  CHECK(matched.by_frame.size() == 3);
  CHECK(matched.unmatched == 1);
  CHECK(matched.by_frame.count({1, 0, 1}) == 1);
  CHECK(matched.by_frame.count({1, 1, 0}) == 1);
}

TEST_CASE("Missing frames count as infinite errors", "[results]") {
  const GroundTruth truth = SmallTruth();
  const MatchedResults matched = MatchResults({Result(0, 1, Pose(0.0)), Result(2, 1, Pose(0.0))}, truth, "r.csv");
  std::map<int, ObjectModel> models;
  for (int obj_id : {1, 2}) models.emplace(obj_id, ObjectModelFromMetres({{0, 0, 0}, {0.1, 0, 0}}, 0.1));
  const std::vector<FrameErrorRecord> records = ComputeFrameErrors(truth, models, matched, ErrorOptions{});
  REQUIRE(records.size() == 10);
  int with_estimate = 0;
  for (const FrameErrorRecord& record : records) {
    if (record.has_estimate) {
      ++with_estimate;
      CHECK(record.error.add == Approx(0.0).margin(1e-12));
    } else {
      CHECK(std::isinf(record.error.add));
      CHECK(std::isinf(record.error.adds));
      CHECK(record.error.adds_point_recall == 0.0);
    }
  }
  CHECK(with_estimate == 2);
}

TEST_CASE("Bad results are input errors, never a crash", "[results]") {
  const GroundTruth truth = SmallTruth();
  SECTION("unknown obj_id") {
    CHECK_THROWS_AS(MatchResults({Result(0, 77, Pose(0.0))}, truth, "r.csv"), InputError);
  }
  SECTION("unknown scene_id") {
    FrameResult result = Result(0, 1, Pose(0.0));
    result.scene_id = 5;
    CHECK_THROWS_AS(MatchResults({result}, truth, "r.csv"), InputError);
  }
  SECTION("NaN in a pose") {
    CHECK_THROWS_AS(MatchResults({Result(0, 1, Pose(std::nan("")))}, truth, "r.csv"), InputError);
  }
  SECTION("non-orthonormal rotation") {
    Rigid3d pose = Pose(0.0);
    pose.rotation(0, 0) = 1.1;
    CHECK_THROWS_AS(MatchResults({Result(0, 1, pose)}, truth, "r.csv"), InputError);
  }
  SECTION("duplicated frame") {
    CHECK_THROWS_AS(MatchResults({Result(3, 1, Pose(0.0)), Result(3, 1, Pose(0.01))}, truth, "r.csv"),
                    InputError);
  }
  SECTION("episode_id naming another object's episode") {
    FrameResult result = Result(0, 1, Pose(0.0));
    result.episode_id = 1;
    CHECK_THROWS_AS(MatchResults({result}, truth, "r.jsonl"), InputError);
  }
  SECTION("an object tracked twice in a scene needs episode_id") {
    GroundTruth twice = truth;
    twice.episodes[1].info.obj_id = 1;
    CHECK_THROWS_AS(MatchResults({Result(0, 1, Pose(0.0))}, twice, "r.csv"), InputError);
    FrameResult result = Result(0, 1, Pose(0.0));
    result.episode_id = 1;
    CHECK(MatchResults({result}, twice, "r.jsonl").by_frame.count({1, 1, 0}) == 1);
  }
}

TEST_CASE("Bad BOP CSV files are input errors", "[results]") {
  const testing::TemporaryDirectory temporary;
  const fs::path dir = temporary.path();
  const std::string header = "scene_id,im_id,obj_id,score,R,t,time\n";
  const std::string good_rotation = "1 0 0 0 1 0 0 0 1";
  SECTION("a good file loads, the method named before the first underscore") {
    WriteFileAtomically(dir / "mytracker_rrbench-test.csv", header + "1,0,1,1," + good_rotation + ",0 0 1000,0.02\n");
    const MethodResults loaded = LoadResults(dir / "mytracker_rrbench-test.csv");
    CHECK(loaded.method == "mytracker");
    REQUIRE(loaded.results.size() == 1);
    CHECK(loaded.results[0].cam_from_obj->translation.z() == Approx(1.0));
  }
  SECTION("wrong column count") {
    WriteFileAtomically(dir / "a.csv", header + "1,0,1,1," + good_rotation + ",0 0 1000\n");
    CHECK_THROWS_AS(LoadResults(dir / "a.csv"), InputError);
  }
  SECTION("NaN") {
    WriteFileAtomically(dir / "a.csv", header + "1,0,1,1," + good_rotation + ",0 nan 1000,0.02\n");
    CHECK_THROWS_AS(LoadResults(dir / "a.csv"), InputError);
  }
  SECTION("non-orthonormal rotation") {
    WriteFileAtomically(dir / "a.csv", header + "1,0,1,1,1 0 0 0 2 0 0 0 1,0 0 1000,0.02\n");
    CHECK_THROWS_AS(LoadResults(dir / "a.csv"), InputError);
  }
  SECTION("two results files in one folder") {
    WriteFileAtomically(dir / "a.csv", header);
    WriteFileAtomically(dir / "b.jsonl", "");
    CHECK_THROWS_AS(LoadResults(dir), InputError);
  }
}

TEST_CASE("FoundationPose ob_in_cam folders load as 4x4 matrices in metres", "[results]") {
  const testing::TemporaryDirectory temporary;
  const fs::path dir = temporary.path();
  WriteFileAtomically(dir / "000001_000002" / "ob_in_cam" / "000003.txt",
                      "1.000000000000000000e+00 0 0 1.0e-01\n0 1 0 0\n0 0 1 5.0e-01\n0 0 0 1\n");
  WriteFileAtomically(dir / "000001_000002" / "ob_in_cam" / "000004.txt",
                      "0 -1 0 0\n1 0 0 0\n0 0 1 0.5\n0 0 0 1\n");
  const MethodResults loaded = LoadResults(dir, "foundationpose");
  CHECK(loaded.method == "foundationpose");
  REQUIRE(loaded.results.size() == 2);
  CHECK(loaded.results[0].scene_id == 1);
  CHECK(loaded.results[0].obj_id == 2);
  CHECK(loaded.results[0].im_id == 3);
  CHECK(loaded.results[0].cam_from_obj->translation.x() == Approx(0.1));
  CHECK(loaded.results[1].cam_from_obj->rotation(1, 0) == Approx(1.0));
  CHECK(loaded.files.size() == 2);

  SECTION("a matrix with the wrong number of values") {
    WriteFileAtomically(dir / "000001_000002" / "ob_in_cam" / "000005.txt", "1 0 0 0\n0 1 0 0\n0 0 1\n");  // 11 values
    CHECK_THROWS_AS(LoadResults(dir), InputError);
  }
  SECTION("NaN") {
    WriteFileAtomically(dir / "000001_000002" / "ob_in_cam" / "000005.txt", "1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
    CHECK_THROWS_AS(LoadResults(dir), InputError);
  }
  SECTION("a non-orthonormal rotation") {
    WriteFileAtomically(dir / "000001_000002" / "ob_in_cam" / "000005.txt", "2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
    CHECK_THROWS_AS(LoadResults(dir), InputError);
  }
  SECTION("a folder not named <scene_id>_<obj_id>") {
    for (const char* name : {"scene1", "000001_", "_000002", "000001_000002_3", "99999999999_000002"}) {
      const testing::TemporaryDirectory other;
      WriteFileAtomically(other.path() / name / "ob_in_cam" / "000001.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
      INFO(name);
      CHECK_THROWS_WITH(LoadResults(other.path()), Catch::Contains("a parent folder named <scene_id>_<obj_id>"));
    }
  }
  // Issue 16: a frame name past the int range made std::stoi throw std::out_of_range, not an InputError.
  SECTION("a frame file whose name is no image id") {
    WriteFileAtomically(dir / "000001_000002" / "ob_in_cam" / "99999999999.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
    CHECK_THROWS_WITH(LoadResults(dir), Catch::Contains("99999999999.txt") && Catch::Contains("decimal image id"));
  }
}

}  // namespace
}  // namespace rrbench::metrics
