#pragma once
// Docking-pose IK: joint configurations at which the TCP frame equals the AUV's grasp frame
// somewhere along an approach path (docs/design.md "Words").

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
enum class NoPoseReason { kNone, kOutOfReach, kJointLimits, kCollision, kNotFound, kSolverError };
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

  /// Residual, limits and clearance of q at its best s on path; true when it is a docking pose.
  bool verify(const ApproachPath& path, const JointVector& q, DockingPose* pose) const;

  /// Why path has no docking pose, judged from its geometry alone: kOutOfReach when the path
  /// line passes farther from the first joint's origin than reach_upper_bound(), else kNone.
  NoPoseReason reach_check(const ApproachPath& path) const;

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

  const KinematicChain& chain_;
  const ClearanceModel* clearance_;
  DockingPoseOptions options_;
  JointVector weights_;
  std::vector<JointVector> seeds_;
  double reach_bound_m_ = 0.0;  // reach_upper_bound(chain_), m
};

}  // namespace dockplan::solver
