// DockingPoseSolver::nearest_attempt: why a path without a docking pose has none, told from the
// attempt that came nearest (what `dockplan ik` says when no seed converged).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "ik/docking_pose_fast.hpp"
#include "ik/docking_residual.hpp"

namespace dockplan::solver {
namespace {

// Position (m) and orientation (rad) parts of docking_error(), apart.
std::pair<double, double> error_parts(const KinematicChain& chain, const internal::DockingTarget& target,
                                      const JointVector& q) {
  const TipPose<double> pose = chain.tip_pose(q.data());
  const double s = target.d.dot(pose.p_RT - target.p_DP);
  const double position = (pose.p_RT - target.p_DP - s * target.d).norm();
  if (target.mode == OrientationMode::kFull) {
    const Eigen::Matrix3d E = target.R_DG.transpose() * pose.R_RT;
    const Eigen::Vector3d v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
    return {position, std::atan2(0.5 * v.norm(), 0.5 * (E.trace() - 1.0))};
  }
  const Eigen::Vector3d x0 = pose.R_RT.col(0);
  return {position, std::atan2(x0.cross(-target.d).norm(), x0.dot(-target.d))};
}

// How far q lies beyond joint i's limits (<= 0: within them), in the joint's unit.
double beyond_limits(const Joint& j, double q) {
  return std::max(j.limits.lower - q, q - j.limits.upper);
}

}  // namespace

NearestAttempt DockingPoseSolver::nearest_attempt(const ApproachPath& path) const {
  const internal::DockingTarget target = internal::DockingTarget::Of(path, options_);
  NearestAttempt best;
  best.reach_bound_m = reach_bound_m_;
  const Eigen::Vector3d r = chain_.joint(0).X_PJ.translation() - path.p_DP();
  const Eigen::Vector3d& d = path.direction().d();
  best.path_distance_m = (r - d * d.dot(r)).norm();
  double best_error = std::numeric_limits<double>::infinity();
  const internal::DockingTarget held = target_for(path);
  for (const JointVector& seed : seeds_) {
    const JointVector start = seed_for(path, held, seed);
    const internal::FastSolve fast =
        internal::solve_docking_lm(chain_, held, start, reference_for(start), weights_, options_);
    JointVector q = fast.q;
    wrap_into_limits(&q);
    const auto [position, angle] = error_parts(chain_, target, q);
    const double error = std::hypot(position, angle);
    if (!(error < best_error)) continue;
    best_error = error;
    best.q = q;
    best.position_error_m = position;
    best.orientation_error_rad = angle;
  }
  if (best.q.size() == 0) return best;

  double worst = 0.0;
  for (int i = 0; i < chain_.dof(); ++i) {
    const double beyond = beyond_limits(chain_.joint(i), best.q[i]);
    if (beyond > worst) worst = beyond, best.joint = i;
  }
  if (best.joint >= 0) {
    best.binding = NoPoseReason::kJointLimits;
    return best;
  }
  if (clearance_ != nullptr) {
    ClearancePair pair;
    const double clearance = clearance_->min_clearance(best.q.data(), &pair);
    if (clearance < options_.clearance_m) {
      best.binding = NoPoseReason::kCollision;
      best.clearance_m = clearance;
      best.link_a = std::string(pair.link_a);
      best.link_b = std::string(pair.link_b);
      return best;
    }
  }
  best.binding = NoPoseReason::kOutOfReach;
  return best;
}

}  // namespace dockplan::solver
