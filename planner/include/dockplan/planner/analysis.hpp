#pragma once
// The result of a dockability analysis in memory (docs/design.md "Data flow" 1, "File formats"):
// per approach direction the docking poses of every grid path, the dockability metric, the
// feasible and guaranteed regions and the optimal approach paths. analysis.json is this, written.

#include <optional>
#include <string>
#include <vector>

#include "dockplan/planner/study.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {

/// One docking pose of one grid path.
struct AnalyzedPose {
  int i = 0;                    ///< grid index along h (u offset)
  int j = 0;                    ///< grid index along w (v offset)
  double s_m = 0.0;             ///< along-path parameter of the grasp point, m
  solver::JointVector q;        ///< joint positions, rad (m)
  double clearance_m = 0.0;     ///< smallest checked distance, m (+inf when not checked)
  double manipulability = 0.0;  ///< Yoshikawa index: product of the singular values of J(q)
};

/// Connected sets of grid paths (4-neighbourhood: paths sharing a grid edge).
struct RegionComponent {
  int path_count = 0;
  double u_min_m = 0.0, u_max_m = 0.0;  ///< bounding box of the component's offsets, m
  double v_min_m = 0.0, v_max_m = 0.0;
  double centroid_u_m = 0.0, centroid_v_m = 0.0;
};

/// A set of grid paths labelled by component: label[k] is the component of flat path k, -1 when
/// the path is not in the set. Components are numbered in order of their first path (flat order).
struct RegionMap {
  std::vector<int> label;
  std::vector<RegionComponent> components;
  int count = 0;  ///< paths in the set
};

/// An optimal approach path of one direction: centre (u, v) on the projection plane, the circle
/// that defines it and the guaranteed offset: the distance from the centre to the nearest path
/// not in the guaranteed region Q (paths off the grid count as not in Q); 0 when the centre's
/// own nearest path is not in Q.
struct OptimalPath {
  double u_m = 0.0;
  double v_m = 0.0;
  double radius_m = 0.0;
  double guaranteed_offset_m = 0.0;
  bool in_region = false;  ///< the centre's nearest grid path is in Q
};

/// Everything the analysis found for one approach direction. Arrays over paths have n·n entries
/// in flat order (i·n + j).
struct DirectionAnalysis {
  StudyDirection direction;
  std::vector<double> offsets_m;  ///< the n grid coordinates, the same for u and v, m
  std::vector<int> pose_count;    ///< docking poses per path
  /// Poses of path k are poses[first_pose[k] .. first_pose[k+1]); n·n + 1 entries.
  std::vector<int> first_pose;
  std::vector<AnalyzedPose> poses;  ///< grouped by path, flat order
  std::vector<double> metric_mps;   ///< m(P), m/s; 0 where infeasible
  /// Index into poses of the pose that attains m(P) (the nominal docking pose); -1 if infeasible.
  std::vector<int> best_pose;
  RegionMap feasible;    ///< paths with a docking pose
  RegionMap guaranteed;  ///< Q = {P : m(P) >= v_th}
  std::optional<OptimalPath> mec;        ///< paper's: centre of Q's minimal enclosing circle
  std::optional<OptimalPath> inscribed;  ///< centre of the largest circle inside Q
  /// Spearman rank correlation over feasible paths between the manipulability of the best pose
  /// and m(P); NaN when undefined (fewer than 2 feasible paths or a constant ranking).
  double manipulability_spearman = 0.0;
};

/// How the analysis searches for docking poses: the settings besides the study that change its
/// result, recorded in analysis.json (`pose_search`) so that a later solve of another direction
/// (the service's on-demand solve) searches the same way.
struct PoseSearch {
  /// Spacing of the paths solved by multi-start (DockingPoseSolver::solve_all), m [0.2]. All other
  /// paths, and these again, are solved by continuation: seeded from the poses of their solved
  /// neighbours (solve_from), sweeping the grid until no new pose appears. A feasible island or a
  /// branch narrower than this spacing and not connected to one it reaches can be missed.
  double seed_spacing_m = 0.2;
  /// Deterministic multi-start seeds per seeding path (DockingPoseOptions::seeds) [16]. Each
  /// branch spans many seeding paths and continuation carries a pose found at any of them to
  /// the whole branch, so a few seeds per path find what 64 find at one path.
  int multistart_seeds = 16;
  /// Most continuation sweeps per direction (alternating raster order) [6].
  int max_sweeps = 6;

  bool operator==(const PoseSearch&) const = default;
};

/// A whole analysis: the model it was computed for, the study, the pose search, one entry per
/// study direction (in the study's order).
struct Analysis {
  std::string model_name;
  std::string model_sha256;   ///< SHA-256 of the URDF file's bytes, hex
  std::string limits_sha256;  ///< SHA-256 of the joint_limits.yaml bytes, hex ("" when none)
  std::vector<std::string> joint_names;
  Study study;
  PoseSearch search;
  std::vector<DirectionAnalysis> directions;
};

}  // namespace dockplan::planner
