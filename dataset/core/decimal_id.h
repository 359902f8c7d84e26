#pragma once

#include <optional>
#include <string_view>

namespace rrbench {

/// The id written as `text`: one to nine decimal digits and nothing else (no sign, no space, no
/// tail), so every value fits an int. The form of every id rrbench reads as text: BOP object and
/// image ids as JSON keys, benchmark.json's object ids, scene folders and frame file names.
/// std::stoi alone skips leading space, takes a sign, ignores a tail ("1x" reads as 1) and
/// throws std::out_of_range past 2^31 (issue 16, docs/fuzzing.md). nullopt for anything else.
std::optional<int> ParseDecimalId(std::string_view text);

}  // namespace rrbench
