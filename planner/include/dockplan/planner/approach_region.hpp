#pragma once
// Feasible approach regions and the guaranteed region (docs/design.md "Words") as connected sets of
// grid paths.

#include <span>
#include <vector>

#include "dockplan/planner/analysis.hpp"

namespace dockplan::planner {

/// Labels the paths with in_set[k] != 0 (n·n flags, flat order) by connected component under the
/// 4-neighbourhood; offsets_m (n values) give each component's box and centroid in metres.
RegionMap label_regions(std::span<const char> in_set, std::span<const double> offsets_m);

}  // namespace dockplan::planner
