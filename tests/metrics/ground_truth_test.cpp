#include "metrics/ground_truth.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "dataset/core/atomic_file.h"
#include "dataset/core/input_error.h"
#include "support/temporary_directory.h"

namespace rrbench::metrics {
namespace {

TEST_CASE("The scoring context round trips its objects", "[ground_truth]") {
  const testing::TemporaryDirectory temporary;
  GroundTruth truth;
  truth.families = {"drone", "franka"};
  truth.objects = {{3, {"quad1", "drone"}}, {12, {"soup", "franka"}}};
  const auto path = temporary.path() / "scoring_context.json";
  WriteScoringContext(truth, path);
  const GroundTruth back = ReadScoringContext(path);
  CHECK(back.families == truth.families);
  REQUIRE(back.objects.size() == 2);
  CHECK(back.objects.at(12).name == "soup");
}

// Issue 16 (docs/fuzzing.md): the object-id keys were read with std::stoi alone, which ignored a
// tail ("1x" read as object 1) and took a sign or leading space.
TEST_CASE("The scoring context's object ids are decimal digits only", "[ground_truth]") {
  const testing::TemporaryDirectory temporary;
  GroundTruth truth;
  truth.families = {"drone"};
  truth.objects = {{1, {"quad1", "drone"}}};
  const auto path = temporary.path() / "scoring_context.json";
  WriteScoringContext(truth, path);
  const nlohmann::json written = nlohmann::json::parse(ReadFileToString(path));
  for (const std::string key : {"1x", " 1", "+1", "0", "99999999999"}) {
    INFO('"' << key << '"');
    nlohmann::json document = written;
    document["objects"][key] = document["objects"]["1"];
    document["objects"].erase("1");
    WriteFileAtomically(path, document.dump());
    CHECK_THROWS_WITH(ReadScoringContext(path), Catch::Contains("scoring_context.json") &&
                                                    Catch::Contains("expected a positive integer obj_id as key"));
  }
}

}  // namespace
}  // namespace rrbench::metrics
