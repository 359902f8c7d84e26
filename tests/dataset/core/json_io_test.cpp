#include "dataset/core/json_io.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <string>

#include "dataset/core/input_error.h"
#include "support/temporary_directory.h"

namespace rrbench {
namespace {

std::string Nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

// Issue 16 (docs/fuzzing.md): a file nested two million deep parsed (nlohmann's parser does not
// recurse), then overflowed the stack when a reader copied the value (UnknownMembers), a crash
// instead of one line and exit 2.
TEST_CASE("A JSON file nested deeper than any rrbench file is refused before it is parsed", "[json_io]") {
  testing::TemporaryDirectory temporary;
  const auto path = temporary / "deep.json";
  auto read = [&](const std::string& text) {
    std::ofstream(path, std::ios::trunc) << text;
    return ReadJsonFile(path);
  };
  CHECK(read(Nested(256)).is_array());
  CHECK_THROWS_WITH(read(Nested(257)), Catch::Contains("deep.json") && Catch::Contains("nested at most 256"));
  CHECK_THROWS_AS(read("{\"elev\": " + Nested(2000000) + "}"), InputError);
  // Brackets inside strings (escaped quotes too) are text, not nesting.
  const nlohmann::json text = read("{\"a\": \"" + std::string(300, '[') + "\\\"" + std::string(300, '{') + "\", \"b\": [1]}");
  CHECK(text.at("a").get<std::string>().size() == 601);
  CHECK(text.at("b").at(0) == 1);
}

}  // namespace
}  // namespace rrbench
