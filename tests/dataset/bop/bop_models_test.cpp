#include "dataset/bop/bop_models.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "dataset/core/random.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

using testing::TemporaryDirectory;

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream << text;
  REQUIRE(stream.good());
}

ModelInfo RandomInfo(Rng& rng, int discrete_count, int continuous_count) {
  ModelInfo info;
  info.diameter = rng.Uniform(0.01, 0.5);
  info.min = Eigen::Vector3d(rng.Uniform(-0.2, 0), rng.Uniform(-0.2, 0), rng.Uniform(-0.2, 0));
  info.size = Eigen::Vector3d(rng.Uniform(0, 0.4), rng.Uniform(0, 0.4), rng.Uniform(0, 0.4));
  for (int i = 0; i < discrete_count; ++i) {
    info.symmetries_discrete.emplace_back(
        rng.UniformRotation(),
        Eigen::Vector3d(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1)));
  }
  for (int i = 0; i < continuous_count; ++i) {
    ContinuousSymmetry symmetry;
    symmetry.axis = rng.UnitVector();
    symmetry.offset = Eigen::Vector3d(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
    info.symmetries_continuous.push_back(symmetry);
  }
  return info;
}

double MaxDifference(const ModelInfo& a, const ModelInfo& b) {
  double difference = std::abs(a.diameter - b.diameter);
  difference = std::max(difference, (a.min - b.min).cwiseAbs().maxCoeff());
  difference = std::max(difference, (a.size - b.size).cwiseAbs().maxCoeff());
  REQUIRE(a.symmetries_discrete.size() == b.symmetries_discrete.size());
  for (size_t i = 0; i < a.symmetries_discrete.size(); ++i) {
    difference = std::max(difference, (a.symmetries_discrete[i].ToMatrix() -
                                       b.symmetries_discrete[i].ToMatrix()).cwiseAbs().maxCoeff());
  }
  REQUIRE(a.symmetries_continuous.size() == b.symmetries_continuous.size());
  for (size_t i = 0; i < a.symmetries_continuous.size(); ++i) {
    difference = std::max(difference, (a.symmetries_continuous[i].axis -
                                       b.symmetries_continuous[i].axis).cwiseAbs().maxCoeff());
    difference = std::max(difference, (a.symmetries_continuous[i].offset -
                                       b.symmetries_continuous[i].offset).cwiseAbs().maxCoeff());
  }
  return difference;
}

TEST_CASE("ModelPath names BOP model files with six-digit ids", "[bop_models]") {
  CHECK(ModelPath("/data/lm/models", 1) == std::filesystem::path("/data/lm/models/obj_000001.ply"));
  CHECK(ModelPath("models", 123456) == std::filesystem::path("models/obj_123456.ply"));
  CHECK(ModelPath("models", 0).filename() == "obj_000000.ply");
  CHECK_THROWS_AS(ModelPath("models", -1), InputError);
}

TEST_CASE("WriteModelsInfo then ReadModelsInfo round-trips every field", "[bop_models]") {
  TemporaryDirectory dir;
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    std::map<int, ModelInfo> infos;
    infos[1] = RandomInfo(rng, 0, 0);
    infos[2] = RandomInfo(rng, 3, 0);
    infos[10] = RandomInfo(rng, 0, 1);
    infos[123] = RandomInfo(rng, 1, 2);
    WriteModelsInfo(infos, dir / "models");
    const std::map<int, ModelInfo> read = ReadModelsInfo(dir / "models");
    REQUIRE(read.size() == infos.size());
    for (const auto& [obj_id, info] : infos) {
      REQUIRE(read.count(obj_id) == 1);
      CHECK(MaxDifference(read.at(obj_id), info) < 1e-12);
    }
  }
}

TEST_CASE("WriteModelsInfo writes millimetres in BOP's layout, ids in numeric order",
          "[bop_models]") {
  TemporaryDirectory dir;
  std::map<int, ModelInfo> infos;
  infos[2].diameter = 0.1;
  infos[10].diameter = 0.25;
  infos[10].min = Eigen::Vector3d(-0.05, -0.01, 0.0);
  infos[10].size = Eigen::Vector3d(0.1, 0.02, 0.2);
  infos[10].symmetries_discrete.emplace_back(AxisAngleRotation(Eigen::Vector3d::UnitZ(), M_PI),
                                             Eigen::Vector3d(0, 0, 0.003));
  infos[10].symmetries_continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0.001, 0)});
  WriteModelsInfo(infos, dir.path());
  const std::string text = ReadFileToString(dir / "models_info.json");
  CHECK(text.find("\"2\"") < text.find("\"10\""));
  const nlohmann::json json = nlohmann::json::parse(text);
  CHECK(json["2"]["diameter"].get<double>() == Approx(100.0).epsilon(1e-15));
  CHECK_FALSE(json["2"].contains("symmetries_discrete"));
  const nlohmann::json& entry = json["10"];
  CHECK(entry["diameter"].get<double>() == Approx(250.0).epsilon(1e-15));
  CHECK(entry["min_x"].get<double>() == Approx(-50.0).epsilon(1e-15));
  CHECK(entry["size_z"].get<double>() == Approx(200.0).epsilon(1e-15));
  REQUIRE(entry["symmetries_discrete"].size() == 1);
  REQUIRE(entry["symmetries_discrete"][0].size() == 16);
  CHECK(entry["symmetries_discrete"][0][0].get<double>() == Approx(-1.0));
  CHECK(entry["symmetries_discrete"][0][11].get<double>() == Approx(3.0));  // t_z in mm
  CHECK(entry["symmetries_discrete"][0][15].get<double>() == 1.0);
  CHECK(entry["symmetries_continuous"][0]["axis"] == nlohmann::json({0.0, 0.0, 1.0}));
  CHECK(entry["symmetries_continuous"][0]["offset"][1].get<double>() == Approx(1.0));
}

TEST_CASE("ReadModelsInfo reads a BOP file into metres", "[bop_models]") {
  TemporaryDirectory dir;
  WriteText(dir / "models_info.json", R"({
    "1": {"diameter": 102.099, "min_x": -37.9343, "min_y": -38.7996, "min_z": -45.8845,
          "size_x": 75.8686, "size_y": 77.5992, "size_z": 91.769},
    "5": {"diameter": 100, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 10, "size_y": 20, "size_z": 30,
          "symmetries_discrete": [[-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 15.5, 0, 0, 0, 1]]},
    "7": {"diameter": 50, "min_x": -1, "min_y": -2, "min_z": -3, "size_x": 2, "size_y": 4, "size_z": 6,
          "symmetries_continuous": [{"axis": [0, 0, 2], "offset": [0, 0, 12]}]}
  })");
  const std::map<int, ModelInfo> infos = ReadModelsInfo(dir.path());
  REQUIRE(infos.size() == 3);
  const ModelInfo& first = infos.at(1);
  CHECK(first.diameter == Approx(0.102099).epsilon(1e-14));
  CHECK((first.min - Eigen::Vector3d(-0.0379343, -0.0387996, -0.0458845)).norm() < 1e-15);
  CHECK((first.size - Eigen::Vector3d(0.0758686, 0.0775992, 0.091769)).norm() < 1e-15);
  CHECK(first.symmetries_discrete.empty());
  CHECK(first.symmetries_continuous.empty());
  REQUIRE(infos.at(5).symmetries_discrete.size() == 1);
  const Rigid3d& flip = infos.at(5).symmetries_discrete[0];
  CHECK((flip.rotation - Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()).norm() == 0.0);
  CHECK((flip.translation - Eigen::Vector3d(0, 0, 0.0155)).norm() < 1e-15);
  REQUIRE(infos.at(7).symmetries_continuous.size() == 1);
  CHECK(infos.at(7).symmetries_continuous[0].axis == Eigen::Vector3d::UnitZ());  // normalised
  CHECK((infos.at(7).symmetries_continuous[0].offset - Eigen::Vector3d(0, 0, 0.012)).norm() < 1e-15);
}

TEST_CASE("ReadModelsInfo names the file and key path of what is wrong", "[bop_models]") {
  TemporaryDirectory dir;
  const std::filesystem::path file = dir / "models_info.json";
  const std::string good_fields =
      R"("diameter": 10, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1, "size_z": 1)";
  struct Case {
    std::string description;
    std::string text;
    std::string field;  // the key path InputError::field() must give
  };
  const std::vector<Case> cases = {
      {"invalid JSON", "{\"1\": {\"diameter\": 10,,}}", ""},
      {"truncated JSON", "{\"1\": {\"diameter\": 10", ""},
      {"not an object", "[1, 2]", ""},
      {"non-numeric id", "{\"one\": {" + good_fields + "}}", "\"one\""},
      {"negative id", "{\"-1\": {" + good_fields + "}}", "\"-1\""},
      {"entry not an object", "{\"3\": 5}", "\"3\""},
      {"missing diameter", R"({"3": {"min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1, "size_z": 1}})",
       "\"3\".diameter"},
      {"string for a number", R"({"3": {"diameter": 10, "min_x": "0", "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1, "size_z": 1}})",
       "\"3\".min_x"},
      {"negative size", R"({"3": {"diameter": 10, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": -1, "size_z": 1}})",
       "\"3\".size_y"},
      {"unknown key", "{\"3\": {" + good_fields + ", \"symmetries_discrte\": []}}",
       "\"3\".symmetries_discrte"},
      {"non-orthonormal discrete symmetry",
       "{\"3\": {" + good_fields +
           ", \"symmetries_discrete\": [[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],"
           " [1.001,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]]}}",
       "\"3\".symmetries_discrete[1]"},
      {"reflection as discrete symmetry",
       "{\"3\": {" + good_fields + ", \"symmetries_discrete\": [[-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]]}}",
       "\"3\".symmetries_discrete[0]"},
      {"15 numbers", "{\"3\": {" + good_fields + ", \"symmetries_discrete\": [[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0]]}}",
       "\"3\".symmetries_discrete[0]"},
      {"bad last row", "{\"3\": {" + good_fields + ", \"symmetries_discrete\": [[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]]}}",
       "\"3\".symmetries_discrete[0]"},
      {"zero axis", "{\"3\": {" + good_fields + R"(, "symmetries_continuous": [{"axis": [0,0,0], "offset": [0,0,0]}]}})",
       "\"3\".symmetries_continuous[0].axis"},
      {"short offset", "{\"3\": {" + good_fields + R"(, "symmetries_continuous": [{"axis": [0,0,1], "offset": [0,0]}]}})",
       "\"3\".symmetries_continuous[0].offset"},
      {"missing offset", "{\"3\": {" + good_fields + R"(, "symmetries_continuous": [{"axis": [0,0,1]}]}})",
       "\"3\".symmetries_continuous[0].offset"},
  };
  for (const Case& test_case : cases) {
    INFO(test_case.description);
    WriteText(file, test_case.text);
    try {
      ReadModelsInfo(dir.path());
      FAIL("accepted");
    } catch (const InputError& error) {
      INFO(error.what());
      CHECK(error.file() == file.string());
      CHECK(error.field() == test_case.field);
      CHECK(std::string(error.what()).find('\n') == std::string::npos);
    }
  }
  std::filesystem::remove(file);
  CHECK_THROWS_AS(ReadModelsInfo(dir.path()), InputError);
}

// Issue 16 (docs/fuzzing.md): models_info.json was parsed with nlohmann directly, without
// ReadJsonFile's nesting limit; it is now read through ReadJsonFile.
TEST_CASE("ReadModelsInfo refuses a file nested deeper than any BOP file", "[bop_models]") {
  TemporaryDirectory dir;
  WriteText(dir / "models_info.json",
            "{\"1\": {\"diameter\": " + std::string(300, '[') + std::string(300, ']') + "}}");
  CHECK_THROWS_WITH(ReadModelsInfo(dir.path()),
                    Catch::Contains("models_info.json: expected JSON nested at most 256 levels deep"));
}

TEST_CASE("ReadModelsInfo accepts rotations rounded within the file tolerance", "[bop_models]") {
  TemporaryDirectory dir;
  // T-LESS style: 120 degrees about z written with 6 significant digits.
  WriteText(dir / "models_info.json",
            R"({"4": {"diameter": 10, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1, "size_z": 1,
               "symmetries_discrete": [[-0.5, -0.866025, 0, 0, 0.866025, -0.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]]}})");
  const std::map<int, ModelInfo> infos = ReadModelsInfo(dir.path());
  REQUIRE(infos.at(4).symmetries_discrete.size() == 1);
  CHECK(RotationAngle(infos.at(4).symmetries_discrete[0].rotation, Eigen::Matrix3d::Identity()) ==
        Approx(2.0 * M_PI / 3.0).epsilon(1e-5));
}

}  // namespace
}  // namespace rrbench
