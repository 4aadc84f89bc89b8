#pragma once
// The dockability analysis (docs/design.md "Data flow" 1): for each direction of a study, every
// docking pose of every grid path, the metric, the regions and the optimal approach paths.

#include <functional>
#include <string_view>
#include <vector>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {

/// How the analysis runs; only `search` changes the result (and is recorded in it).
struct AnalysisOptions {
  /// Worker threads; 0 = every core (std::thread::hardware_concurrency) [0]. The result is the
  /// same for any count: every path's work and its order are fixed, threads only share it out.
  int threads = 0;
  /// Multi-start spacing, seeds and continuation sweeps [PoseSearch's defaults].
  PoseSearch search;
  /// Called with a one-line status as work completes (from worker threads, serialised); may be
  /// empty.
  std::function<void(std::string_view)> progress;
};

/// Runs the analysis of study on chain. clearance may be null; it is used only when the study
/// has collision_checking (then it must not be null: std::invalid_argument). Fills every field
/// of Analysis except model_sha256 and limits_sha256 (the caller knows the files). Throws
/// StudyError (origin "study '<name>'") when the study breaks validate_study() or its grid is
/// wider than study_extent_bound() on this chain, and std::invalid_argument when the study's
/// reference link is not a link fixed to the chain's root.
Analysis analyze(const solver::KinematicChain& chain, const solver::ClearanceModel* clearance,
                 const Study& study, const AnalysisOptions& options = {});

/// The steps after the poses for one direction: nominal pose per path, metric, regions, optimal
/// paths and the manipulability correlation. poses must be grouped by path in flat order with
/// pose_count / first_pose filled and manipulability set. Exposed for tests and for re-scoring a
/// pose set under another policy or threshold.
void evaluate_direction(const Study& study, const solver::KinematicChain& chain,
                        DirectionAnalysis* direction);

/// Yoshikawa's manipulability at q: the product of the singular values of the geometric
/// Jacobian, √det(J Jᵀ) for dof >= 6 and √det(Jᵀ J) for dof < 6 (where det(J Jᵀ) is always 0).
double manipulability(const solver::KinematicChain& chain, const solver::JointVector& q);

/// Spearman's rank correlation of x and y (average ranks for ties); NaN when fewer than two
/// values or either ranking is constant.
double spearman(std::span<const double> x, std::span<const double> y);

}  // namespace dockplan::planner
