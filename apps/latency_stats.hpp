#pragma once
// Median and tail percentiles of measured durations, for the *-bench commands.

#include <algorithm>
#include <cmath>
#include <vector>

namespace dockplan::apps {

/// The p-th percentile (0..100, nearest rank) of already sorted values; NaN when empty.
inline double percentile_of_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sorted.size()));
  const auto index = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(sorted.size()))) - 1;
  return sorted[index];
}

/// The p-th percentile (0..100, nearest rank) of values; NaN when empty. Sorts a copy.
inline double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return percentile_of_sorted(values, p);
}

}  // namespace dockplan::apps
