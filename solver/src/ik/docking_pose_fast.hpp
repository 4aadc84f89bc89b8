#pragma once
// Levenberg–Marquardt on the docking residual (Ceres TinySolver, fixed-size for arms of up to 7 joints).

#include "ik/docking_residual.hpp"

namespace dockplan::solver::internal {

/// Result of one fast solve: x = (q, s) and whether the residual reached the tolerance.
struct FastSolve {
  JointVector q;
  double s = 0.0;
  double cost = 0.0;  // ½‖r‖² at the end
  int iterations = 0;
  bool converged = false;
};

/// Runs LM from seed (s starts at the path point nearest the seed's TCP). Redundant systems (axis
/// mode, or more joints than conditions) then walk along the solution set towards `reference`
/// (weighted by `weights`) while staying on it. No allocation for arms of up to 7 joints.
FastSolve solve_docking_lm(const KinematicChain& chain, const DockingTarget& target,
                           const JointVector& seed, const JointVector& reference,
                           const JointVector& weights, const DockingPoseOptions& options);

}  // namespace dockplan::solver::internal
