#pragma once

#include <limits>
#include <vector>

namespace rrbench {

/// The median of `values`: the middle value, or the mean of the two middle values for an even
/// count; `if_empty` when there are none (NaN unless the caller says otherwise, e.g. 0 for "not
/// measured" in a benchmark report).
double Median(std::vector<double> values, double if_empty = std::numeric_limits<double>::quiet_NaN());

}  // namespace rrbench
