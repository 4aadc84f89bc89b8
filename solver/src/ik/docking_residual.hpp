#pragma once
// The docking conditions of one approach path as functions of x = (q, s), with exact Jacobians,
// in the two forms the solvers need: a least-squares residual without spurious zeros for
// Levenberg–Marquardt, and independent equality constraints for Ipopt.

#include <Eigen/Core>

#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver::internal {

/// What a docking pose of one path must satisfy, in the DS (root) frame.
struct DockingTarget {
  Eigen::Vector3d p_DP;  // projected point of the path
  Eigen::Vector3d d;     // travel direction
  Eigen::Matrix3d R_DG;  // grasp frame
  OrientationMode mode = OrientationMode::kFull;
  // Projection-plane basis: needed in axis mode only (zero is fine for full mode).
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();

  static DockingTarget Of(const ApproachPath& path, const DockingPoseOptions& options) {
    const ApproachDirection& a = path.direction();
    return {path.p_DP(), a.d(), a.R_DG(options.roll_rad), options.mode, a.h(), a.w()};
  }
};

/// Rows of the least-squares residual: 3 position + 9 (full: X - G, all three axes) or
/// + 3 (axis: x_TCP + d). Zero exactly at docking poses, nowhere else.
inline constexpr int kFullLsRows = 12;
inline constexpr int kAxisLsRows = 6;
inline int ls_rows(OrientationMode mode) {
  return mode == OrientationMode::kFull ? kFullLsRows : kAxisLsRows;
}

/// Rows of the constraint form: 3 position + 3 (full: ½ Σ g_k × x_k) or + 2 (axis: x_TCP·h,
/// x_TCP·w). Independent at a docking pose (what Ipopt's constraint qualification needs); also
/// zero at the frame turned by π, which verification rejects.
inline int constraint_rows(OrientationMode mode) { return mode == OrientationMode::kFull ? 6 : 5; }

/// r = [p_TCP(q) - (p_DP + s d); orientation rows], J (may be null): rows x (n+1), column-major.
void docking_ls_residual(const KinematicChain& chain, const DockingTarget& target, const double* x,
                         double* r, double* J);
void docking_constraints(const KinematicChain& chain, const DockingTarget& target, const double* x,
                         double* g, double* J);

/// Constraint rows in full mode, and the constraint form under the name other solvers (the
/// interception's final-knot conditions) use for a fixed-orientation grasp.
inline constexpr int kDockingResiduals = 6;
inline void docking_residual(const KinematicChain& chain, const DockingTarget& target,
                             const double* x, double* g, double* J) {
  docking_constraints(chain, target, x, g, J);
}

/// Along-path parameter of the point of the path nearest the TCP at q.
double nearest_s(const KinematicChain& chain, const DockingTarget& target, const double* q);

/// Exact error of q at its best s (written to *s): position distance to the path line (m) and
/// the orientation angle (rad; full: angle of R_DGᵀ R, axis: angle between x_TCP and -d),
/// combined as sqrt(m² + rad²).
double docking_error(const KinematicChain& chain, const DockingTarget& target, const double* q,
                     double* s);

}  // namespace dockplan::solver::internal
