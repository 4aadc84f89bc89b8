#pragma once
// Docking-pose IK: joint configurations at which the TCP frame equals the AUV's grasp frame
// somewhere along an approach path (docs/design.md "Words").

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/joint_distance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {

class ClearanceModel;
namespace internal {
struct ChainStructure;
struct DockingTarget;
}

/// Which rotations of the grasp frame a docking pose must match.
enum class OrientationMode {
  kFull,  ///< all three: TCP frame = R_DG(roll)
  kAxis,  ///< TCP x antiparallel to the travel direction d; roll about it free
};

/// One docking pose of a path.
struct DockingPose {
  JointVector q;             ///< joint positions, rad (m)
  double s_m = 0.0;          ///< along-path parameter of the grasp point, m
  double residual = 0.0;     ///< norm of the docking-condition residual (m and rad mixed)
  double clearance_m = 0.0;  ///< smallest checked distance, m (+inf when clearance is not
                             ///< checked; see DockingPoseOptions::report_clearance)
};

/// Why a path has no docking pose, where known.
/// kSolverError: no pose was found and a constrained solve ended in an Ipopt error (invalid
/// number, internal error, memory...), so the path may still have one.
/// kOutOfPlane: an arm that keeps its TCP and TCP x axis in one plane turned by one joint
/// (DockingPoseSolver::plane_distance()), and a path in no such plane.
enum class NoPoseReason { kNone, kOutOfReach, kJointLimits, kCollision, kNotFound, kSolverError, kOutOfPlane };
std::string_view to_string(NoPoseReason reason);

/// Settings of DockingPoseSolver; defaults in brackets.
struct DockingPoseOptions {
  OrientationMode mode = OrientationMode::kFull;  ///< [kFull]
  double roll_rad = 0.0;      ///< vehicle roll φ about its x axis, rad [0]
  double clearance_m = 0.02;  ///< least distance arm–DS and arm–arm, m [0.02]; used only when a
                              ///< ClearanceModel is given
  double tolerance = 1e-9;    ///< largest accepted residual norm [1e-9]
  /// Measure each accepted pose's exact clearance (FCL distance, ~10 µs) for DockingPose::
  /// clearance_m. false: only the fast yes/no check runs (~0.6 µs) and clearance_m is the
  /// clearance_m option, a guaranteed lower bound [true].
  bool report_clearance = true;
  int seeds = 64;             ///< deterministic multi-start seeds of solve_all() [64]
  int constrained_attempts = 8;  ///< most Ipopt runs solve_all() spends on one path [8]
  int max_iterations = 50;    ///< Levenberg–Marquardt iterations per fast solve [50]
  /// Per-joint weights of the joint distance to the reference configuration (axis mode, Ipopt
  /// objective); empty = 1 / velocity limit, i.e. distance in seconds of travel [empty].
  std::vector<double> joint_weights;
  /// Reference configuration a redundant solve stays nearest to; empty = the seed [empty].
  std::vector<double> reference;
  /// Two poses closer than this (joint_distance(), rad or m) are one pose [kSamePoseTolerance].
  double duplicate_tolerance_rad = kSamePoseTolerance;
};

/// All docking poses of a path and, when there are none, why.
struct PathPoses {
  std::vector<DockingPose> poses;
  NoPoseReason reason = NoPoseReason::kNone;
  int constrained_solves = 0;  ///< Ipopt runs solve_all() spent on the path (<= constrained_attempts)
};

/// The attempt that came nearest a docking pose on a path where no seed converged, and the
/// constraint that held it back there (binding): kJointLimits when it lies beyond a joint's
/// limits, kCollision when it is within them but closer than the clearance, kOutOfReach when it
/// is within both and still short of the grasp frame.
struct NearestAttempt {
  NoPoseReason binding = NoPoseReason::kNone;
  JointVector q;                       ///< the attempt, moved by whole turns into the limits where possible
  double position_error_m = 0.0;       ///< TCP to the path line, m
  double orientation_error_rad = 0.0;  ///< TCP frame to the grasp frame (axis mode: x axis to -d), rad
  int joint = -1;                      ///< kJointLimits: the joint farthest beyond its limits
  double clearance_m = 0.0;            ///< kCollision: the least distance, m
  std::string link_a, link_b;          ///< kCollision: the closest pair
  double path_distance_m = 0.0;        ///< the path line's distance from the first joint's origin, m
  double reach_bound_m = 0.0;          ///< reach_upper_bound() of the chain, m
};

/// Solves docking-pose IK for one chain. Thread-safe: const methods may run concurrently.
class DockingPoseSolver {
 public:
  /// clearance may be null (no collision checking). chain and clearance must outlive the solver.
  /// Throws std::invalid_argument naming the option and value when options are invalid
  /// (non-finite or negative clearance_m, tolerance <= 0, negative seeds, weights or reference of
  /// the wrong size, a clearance model of another chain).
  DockingPoseSolver(const KinematicChain& chain, const ClearanceModel* clearance,
                    const DockingPoseOptions& options);

  /// Fast path: Levenberg–Marquardt (Ceres TinySolver) from seed, then verify(); nothing when it
  /// does not converge to a verified pose. Every method taking a seed throws
  /// std::invalid_argument when its size is not chain().dof() or it is not finite.
  std::optional<DockingPose> solve_fast(const ApproachPath& path, const JointVector& seed) const;
  /// Constrained path: Ipopt with limits as bounds and clearance as inequalities, from seed.
  std::optional<DockingPose> solve_constrained(const ApproachPath& path,
                                               const JointVector& seed) const;
  /// The pipeline for one pose: fast from seed, then constrained from seed, then fast and
  /// constrained from the deterministic seeds until one verifies. Nothing when none does.
  std::optional<DockingPose> solve_one(const ApproachPath& path, const JointVector& seed) const;
  /// Every distinct docking pose: deterministic seeds plus warm_starts, fast then constrained,
  /// de-duplicated in joint space.
  PathPoses solve_all(const ApproachPath& path, std::span<const JointVector> warm_starts = {}) const;
  /// Poses reachable from the given seeds only (continuation over a grid): cheaper than
  /// solve_all, finds only the branches the seeds lead to.
  std::vector<DockingPose> solve_from(const ApproachPath& path,
                                      std::span<const JointVector> seeds) const;

  /// For a path whose solve_all() found no pose: the unconstrained Levenberg–Marquardt attempt
  /// from every deterministic seed, the one nearest the grasp frame, and what binds it there.
  /// Costs about as much as solve_all(); meant for telling a person why, not for the analysis.
  NearestAttempt nearest_attempt(const ApproachPath& path) const;

  /// Residual, limits and clearance of q at its best s on path; true when it is a docking pose.
  bool verify(const ApproachPath& path, const JointVector& q, DockingPose* pose) const;

  /// Why path has no docking pose, judged from its geometry alone: kOutOfReach when the path
  /// line passes farther from the first joint's origin than reach_upper_bound(), kOutOfPlane
  /// when plane_distance() exceeds the tolerance, else kNone.
  NoPoseReason reach_check(const ApproachPath& path) const;

  /// A planar arm keeps its TCP and the TCP's x axis in one plane that only one joint, the
  /// turning joint, turns (yaw, pitches and a roll about the TCP x axis, perhaps on a rail along
  /// the yaw axis): in either mode it docks only paths lying in one of those planes. The path
  /// line's distance from the nearest of them, m; NaN for other arms.
  double plane_distance(const ApproachPath& path) const;
  /// True for a planar arm (see plane_distance()).
  bool docks_in_plane_only() const;
  /// A planar arm's turning joint; -1 for other arms.
  int turning_joint() const;
  /// Joints the docking conditions of this mode do not depend on (axis mode: a roll about the
  /// TCP x axis with the TCP on it). A solve leaves them at the seed's value; the deterministic
  /// seeds hold them at options().reference, else mid-range, so their poses do not differ by them.
  const std::vector<int>& free_joints() const;

  const KinematicChain& chain() const { return chain_; }
  const DockingPoseOptions& options() const { return options_; }
  /// The deterministic multi-start seeds (a Halton sequence over the joint box).
  const std::vector<JointVector>& seeds() const { return seeds_; }
  /// Moves each joint by whole turns into its limits where that is possible (continuous joints
  /// into (-π, π]); the pose is unchanged.
  void wrap_into_limits(JointVector* q) const;
  /// True when a and b are the same pose: joint_distance(chain(), a, b) below
  /// options().duplicate_tolerance_rad (false when either holds NaN).
  bool same_pose(const JointVector& a, const JointVector& b) const;

 private:
  void check_seed(const JointVector& seed, const char* what) const;
  JointVector reference_for(const JointVector& seed) const;
  std::optional<DockingPose> accept(const ApproachPath& path, JointVector q, NoPoseReason* why) const;
  // solve_constrained(); *ipopt_error (when not null) is set when Ipopt's run ended in an error.
  std::optional<DockingPose> constrained(const ApproachPath& path, const JointVector& seed,
                                         bool* ipopt_error) const;
  void add_distinct(std::vector<DockingPose>* poses, DockingPose pose) const;
  // The docking conditions of path; on a planar arm and a path in its plane, with the turning
  // joint held (the seed_for of each seed turns it to that plane).
  internal::DockingTarget target_for(const ApproachPath& path) const;
  // seed, with a held turning joint turned to the path's plane (else seed itself).
  JointVector seed_for(const ApproachPath& path, const internal::DockingTarget& target,
                       const JointVector& seed) const;

  const KinematicChain& chain_;
  const ClearanceModel* clearance_;
  DockingPoseOptions options_;
  JointVector weights_;
  std::vector<JointVector> seeds_;
  double reach_bound_m_ = 0.0;  // reach_upper_bound(chain_), m
  std::shared_ptr<const internal::ChainStructure> structure_;
};

}  // namespace dockplan::solver
