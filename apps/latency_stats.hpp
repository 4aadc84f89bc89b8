#pragma once
// Median and tail percentiles of measured durations, for the *-bench commands.

#include <algorithm>
#include <cmath>
#include <vector>

namespace dockplan::apps {

/// The p-th percentile (0..100, nearest rank) of values; NaN when empty. Sorts a copy.
inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
  const auto index = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
  return values[index];
}

}  // namespace dockplan::apps
