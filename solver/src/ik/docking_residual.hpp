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
  // A planar arm whose turning joint has been turned to the plane that holds the path: that joint
  // is held where it is (its Jacobian column is zero in both forms), and the constraint form keeps
  // only the conditions within the plane. With the joint free, the out-of-plane position and the
  // out-of-plane turn of the x axis both depend on it alone, so the full set is rank-deficient at
  // every docking pose, which a KKT solve and Ipopt's constraint qualification cannot take.
  int held_joint = -1;                                       // -1: every joint free
  Eigen::Vector3d plane_normal = Eigen::Vector3d::Zero();   // unit normal of that plane
  // Joints no condition depends on (the held one, a free roll): an arm is redundant only when the
  // conditions leave more than these unknowns free, and only then walks towards the reference.
  int idle_joints = 0;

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
/// With a held joint, the in-plane rows only: with b = n × d in the plane, 2 position (r·d, r·b)
/// + 2 (full: e·n, the pitch, and e·x_G, the roll, of e = ½ Σ g_k × x_k) or + 1 (axis: x_TCP·b).
inline constexpr int kInPlaneFullRows = 4;
inline constexpr int kInPlaneAxisRows = 3;
inline int constraint_rows(const DockingTarget& target) {
  if (target.held_joint < 0) return constraint_rows(target.mode);
  return target.mode == OrientationMode::kFull ? kInPlaneFullRows : kInPlaneAxisRows;
}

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
