#include "dataset/core/statistics.h"

#include <algorithm>

namespace rrbench {

double Median(std::vector<double> values, double if_empty) {
  if (values.empty()) return if_empty;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace rrbench
