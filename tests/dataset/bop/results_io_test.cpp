#include "dataset/bop/results_io.h"

#include <catch2/catch.hpp>
#include <fstream>

#include "dataset/core/file_rotation.h"
#include "dataset/core/json_io.h"
#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

namespace fs = std::filesystem;

std::vector<FrameResult> MakeResults() {
  Rng rng(31);
  std::vector<FrameResult> results;
  for (int im_id = 0; im_id < 5; ++im_id) {
    FrameResult result;
    result.scene_id = 2;
    result.im_id = im_id;
    result.obj_id = 7;
    result.episode_id = 1;
    result.score = rng.Uniform();
    if (im_id != 3) {
      result.cam_from_obj = Rigid3d(rng.UniformRotation(), Eigen::Vector3d(rng.Uniform(-1, 1), 0.1, rng.Uniform(0.5, 2)));
    }
    result.time_s = 0.0123 + im_id * 1e-4;
    result.state = im_id == 3 ? "lost" : "tracking";
    result.module_ms = {{"refine", 1.25}, {"segment", 0.75}};
    result.signals = {{"P", 0.9}, {"S", 0.8}, {"H", 0.1}};
    results.push_back(result);
  }
  return results;
}

TEST_CASE("Results round trip through the BOP CSV and the JSONL", "[results_io]") {
  testing::TemporaryDirectory temporary;
  const std::vector<FrameResult> results = MakeResults();
  WriteBopResultsCsv(results, temporary.path() / "method_bench-test.csv");
  const std::vector<FrameResult> csv = ReadBopResultsCsv(temporary.path() / "method_bench-test.csv");
  REQUIRE(csv.size() == 4);  // the frame without a pose has no row
  CHECK(csv[3].im_id == 4);
  CHECK((csv[3].cam_from_obj->ToMatrix() - results[4].cam_from_obj->ToMatrix()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(csv[0].time_s == results[0].time_s);

  WriteResultsJsonl(results, temporary.path() / "results.jsonl");
  const std::vector<FrameResult> jsonl = ReadResultsJsonl(temporary.path() / "results.jsonl");
  REQUIRE(jsonl.size() == 5);
  CHECK_FALSE(jsonl[3].cam_from_obj.has_value());
  CHECK(jsonl[3].state == "lost");
  CHECK(jsonl[2].module_ms == results[2].module_ms);
  CHECK(jsonl[2].signals == results[2].signals);
  CHECK(jsonl[2].episode_id == 1);
  CHECK((jsonl[4].cam_from_obj->translation - results[4].cam_from_obj->translation).norm() < 1e-12);
}

TEST_CASE("A broken BOP results CSV names the line and the column", "[results_io]") {
  testing::TemporaryDirectory temporary;
  const fs::path path = temporary.path() / "bad.csv";
  const std::string header = "scene_id,im_id,obj_id,score,R,t,time\n";
  const std::string good = "1,0,5,0.9,1 0 0 0 1 0 0 0 1,10 20 500,0.01\n";
  auto error_for = [&](const std::string& body) -> std::string {
    std::ofstream(path, std::ios::trunc) << header << good << body;
    try {
      ReadBopResultsCsv(path);
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  };
  CHECK(error_for("").empty());
  CHECK_THAT(error_for("1,1,5,0.9,1 0 0 0 1 0 0 0 1,10 20 500\n"), Catch::Contains("line 3") && Catch::Contains("7 columns"));
  CHECK_THAT(error_for("1,1,5,0.9,1 0 0 0 1 0 0 0 nan,10 20 500,0.01\n"), Catch::Contains("line 3: R") && Catch::Contains("finite"));
  CHECK_THAT(error_for("1,1,5,0.9,1 0 0 0 2 0 0 0 1,10 20 500,0.01\n"), Catch::Contains("line 3: R") && Catch::Contains("orthonormal"));
  CHECK_THAT(error_for("1,1,5,0.9,1 0 0 0 1 0 0 0 1,10 20,0.01\n"), Catch::Contains("line 3: t") && Catch::Contains("3 numbers"));
  CHECK_THAT(error_for("1,x,5,0.9,1 0 0 0 1 0 0 0 1,10 20 30,0.01\n"), Catch::Contains("line 3: im_id"));
  CHECK_THAT(error_for("1,1.5,5,0.9,1 0 0 0 1 0 0 0 1,10 20 30,0.01\n"), Catch::Contains("line 3: im_id") && Catch::Contains("integer"));
}

TEST_CASE("Both results readers skip blank lines, accept CRLF and count every line", "[results_io]") {
  testing::TemporaryDirectory temporary;
  const fs::path csv_path = temporary.path() / "crlf.csv";
  std::ofstream(csv_path) << "scene_id,im_id,obj_id,score,R,t,time\r\n\r\n"
                          << "1,0,5,0.9,1 0 0 0 1 0 0 0 1,10 20 500,0.01\r\n\n"
                          << "1,1,5,0.9,1 0 0 0 1 0 0 0 1,10 20 500,0.02\r\n";
  const std::vector<FrameResult> csv = ReadBopResultsCsv(csv_path);
  REQUIRE(csv.size() == 2);
  CHECK(csv[1].time_s == 0.02);

  const std::string good = R"({"scene_id":1,"im_id":0,"obj_id":5,"score":0.5,"cam_R_m2c":null,"cam_t_m2c":null})";
  const fs::path jsonl_path = temporary.path() / "crlf.jsonl";
  std::ofstream(jsonl_path) << good << "\r\n\n" << good << "\r\n";
  CHECK(ReadResultsJsonl(jsonl_path).size() == 2);
  std::ofstream(jsonl_path, std::ios::trunc) << good << "\n\n\n{\"scene_id\":\n";
  CHECK_THROWS_WITH(ReadResultsJsonl(jsonl_path), Catch::Contains("line 4") && Catch::Contains("JSON"));
  std::ofstream(csv_path, std::ios::trunc) << "\n1,0,5,0.9,1 0 0 0 1 0 0 0 1,10 20 500\n";
  CHECK_THROWS_WITH(ReadBopResultsCsv(csv_path), Catch::Contains("line 2") && Catch::Contains("7 columns"));
}

TEST_CASE("Near-rotations in results files are projected and flagged; clear non-rotations are rejected",
          "[results][bop]") {
  // tests/data/results/README.md: rows written with two or three decimals, as in bop_toolkit's
  // LM-O test results.
  const std::vector<FrameResult> results =
      ReadBopResultsCsv(RRBENCH_TEST_DATA_DIR "/results/near_rotations_lmo-test.csv");
  REQUIRE(results.size() == 4);
  const double file_r00[4] = {0.78, -0.22, 0.413, 1.0};
  for (int i = 0; i < 4; ++i) {
    CHECK(results[i].rotation_projected == (i < 3));
    CHECK(IsRotation(results[i].cam_from_obj->rotation, 1e-12));
    CHECK(results[i].cam_from_obj->rotation(0, 0) == Approx(file_r00[i]).margin(0.02));  // the nearest one
  }
  CHECK(results[3].cam_from_obj->rotation == Eigen::Matrix3d::Identity());  // kept as written
  CHECK(RotationDeviation(results[0].cam_from_obj->rotation) < 1e-12);
  // The same through the JSONL reader.
  const testing::TemporaryDirectory temporary;
  const fs::path jsonl = temporary.path() / "near.jsonl";
  std::ofstream(jsonl) << R"({"scene_id": 2, "im_id": 3, "obj_id": 1, "score": 1, )"
                       << R"("cam_R_m2c": [0.78, -0.48, 0.39, 0.55, 0.83, -0.07, -0.29, 0.27, 0.92], )"
                       << R"("cam_t_m2c": [1, 2, 300]})" << "\n";
  const std::vector<FrameResult> from_jsonl = ReadResultsJsonl(jsonl);
  CHECK(from_jsonl.at(0).rotation_projected);
  CHECK((from_jsonl.at(0).cam_from_obj->rotation - results[0].cam_from_obj->rotation).cwiseAbs().maxCoeff() < 1e-12);

  // Beyond kRotationProjectionLimit: one line naming the line, the deviation and the determinant.
  const fs::path bad = temporary.path() / "bad.csv";
  std::ofstream(bad) << "scene_id,im_id,obj_id,score,R,t,time\n2,3,1,1,1 0 0 0 1 0 0 0 1,0 0 900,0.1\n"
                     << "2,4,1,1,0.9 0 0 0 1 0 0 0 1,0 0 900,0.1\n";
  try {
    ReadBopResultsCsv(bad);
    FAIL("a matrix off by 0.19 was accepted");
  } catch (const InputError& error) {
    CHECK_THAT(std::string(error.what()), Catch::Contains("line 3: R") && Catch::Contains("by 0.19") &&
                                              Catch::Contains("det 0.9"));
  }
  // A reflection is no near-rotation, however orthonormal.
  std::ofstream(bad, std::ios::trunc) << "2,4,1,1,-1 0 0 0 1 0 0 0 1,0 0 900,0.1\n";
  CHECK_THROWS_AS(ReadBopResultsCsv(bad), InputError);
}

TEST_CASE("A JSONL line with a number out of range is an InputError (found by fuzzing)", "[results][fuzz]") {
  const testing::TemporaryDirectory temporary;
  const fs::path path = temporary.path() / "crash.jsonl";
  std::ofstream(path) << "777777777e777epp\"}\n";  // rrbench_fuzz_results_jsonl, docs/fuzzing.md
  CHECK_THROWS_AS(ReadResultsJsonl(path), InputError);
  std::ofstream(path, std::ios::trunc) << "{\"scene_id\": 1e999}\n";
  CHECK_THROWS_AS(ReadResultsJsonl(path), InputError);
  std::ofstream(temporary.path() / "crash.json") << "[1e999]";
  CHECK_THROWS_AS(ReadJsonFile(temporary.path() / "crash.json"), InputError);
}

// Issue 16 (docs/fuzzing.md): JSONL lines were parsed without ReadJsonFile's nesting limit; a line
// whose `signals` nest two million deep (4 MB) parsed, then overflowed the stack when the reader
// copied them into the result. Every line now goes through ParseJson, as every JSON file does.
TEST_CASE("A JSONL line nested deeper than any rrbench file is refused before it is parsed", "[results][fuzz]") {
  const testing::TemporaryDirectory temporary;
  const fs::path path = temporary.path() / "deep.jsonl";
  const std::string head = R"({"scene_id": 1, "im_id": 0, "obj_id": 1, "score": 1, "signals": {"x": )";
  auto nested = [](int depth) { return std::string(depth, '[') + std::string(depth, ']'); };
  std::ofstream(path) << head << "1}}\n" << head << nested(254) << "}}\n";  // 256 levels in all
  const std::vector<FrameResult> read = ReadResultsJsonl(path);
  REQUIRE(read.size() == 2);
  CHECK(read[1].signals.at("x").is_array());
  std::ofstream(path, std::ios::trunc) << head << "1}}\n" << head << nested(2000000) << "}}\n";
  CHECK_THROWS_WITH(ReadResultsJsonl(path),
                    Catch::Contains("deep.jsonl: line 2: expected JSON nested at most 256 levels deep"));
}

}  // namespace
}  // namespace rrbench
