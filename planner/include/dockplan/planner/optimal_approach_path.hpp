#pragma once
// The optimal approach path of one direction (docs/design.md "Words"), two ways: the paper's centre of
// the minimal enclosing circle of the guaranteed region Q, and the centre of the largest circle
// inside Q. Both exact on the grid sample: the geometry runs on integer grid coordinates with
// CGAL's exact kernels, and metres come only at the end.

#include <optional>
#include <span>

#include "dockplan/planner/analysis.hpp"

namespace dockplan::planner {

struct OptimalPaths {
  std::optional<OptimalPath> mec;        ///< nothing when Q is empty
  std::optional<OptimalPath> inscribed;  ///< nothing when Q is empty
};

/// in_Q: n·n flags (flat order) of the paths in Q on grid. Paths off the grid count as not in Q.
/// MEC: CGAL::Min_circle_2 over an exact-construction kernel; its guaranteed offset is the
/// distance to the nearest path not in Q, or 0 when the centre is not closer to a path of Q than
/// to every path outside Q. Inscribed: the path of Q farthest from every path not in Q (nearest
/// neighbours from a CGAL Delaunay triangulation of the paths not in Q); radius and guaranteed
/// offset are that distance. Ties go to the path nearest the grid centre, then the lowest index.
OptimalPaths optimal_approach_paths(std::span<const char> in_Q, const PathGrid& grid);

}  // namespace dockplan::planner
