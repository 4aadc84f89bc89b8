#pragma once
// Ipopt on the docking conditions: equality constraints, joint limits as bounds, clearance as
// inequality constraints, exact first derivatives; objective: weighted distance to a reference.

#include <optional>

#include "ik/docking_residual.hpp"
#include "ipopt_application.hpp"
#include "dockplan/solver/collision/clearance.hpp"

namespace dockplan::solver::internal {

struct ConstrainedSolve {
  JointVector q;
  double s = 0.0;
  bool solved = false;  // Ipopt reported success (the caller still verifies)
  int status = 0;       // Ipopt::ApplicationReturnStatus of the run
  IpoptOutcome outcome = IpoptOutcome::kNotConverged;
};

/// One Ipopt solve from seed. clearance may be null (no clearance constraints).
ConstrainedSolve solve_docking_ipopt(const KinematicChain& chain, const ClearanceModel* clearance,
                                     const DockingTarget& target, const JointVector& seed,
                                     const JointVector& reference, const JointVector& weights,
                                     const DockingPoseOptions& options);

}  // namespace dockplan::solver::internal
