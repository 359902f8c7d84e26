#include "dataset/core/decimal_id.h"

#include <catch2/catch.hpp>

namespace rrbench {
namespace {

TEST_CASE("An id is one to nine decimal digits and nothing else", "[decimal_id]") {
  CHECK(ParseDecimalId("0") == 0);
  CHECK(ParseDecimalId("000042") == 42);  // BOP's zero-padded scene folders and frame names
  CHECK(ParseDecimalId("999999999") == 999999999);
  // What std::stoi accepted: leading space, a sign, a tail; and what it threw std::out_of_range for.
  for (const char* text : {"", " 1", "+1", "-0", "-1", "1 ", "1x", "0x1", "1e3", "1.0", "9999999999", "2147483648"}) {
    INFO('"' << text << '"');
    CHECK_FALSE(ParseDecimalId(text).has_value());
  }
}

}  // namespace
}  // namespace rrbench
