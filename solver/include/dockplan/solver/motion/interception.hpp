#pragma once
// Interception: the earliest time T and a joint trajectory from the arm's current state that
// ends at a docking pose of a vehicle moving on a predicted straight path (constant velocity,
// fixed attitude): TCP frame = the vehicle's grasp frame at p(T) = p0 + v·T.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {

class DockingPoseSolver;
namespace internal {
class TranscriptionSolver;
}

/// The vehicle's predicted motion in the DS (root) frame.
struct VehicleMotion {
  Eigen::Vector3d p0_m = Eigen::Vector3d::Zero();   ///< grasp point at t = 0, m
  Eigen::Vector3d v_mps = Eigen::Vector3d::Zero();  ///< constant velocity, m/s (speed > 0)
  /// Docked TCP orientation, fixed while the vehicle drifts: ApproachDirection::R_DG(roll).
  Eigen::Matrix3d R_DG = Eigen::Matrix3d::Identity();
};

/// How the arm may arrive.
enum class ArrivalVelocity {
  kRest,  ///< q̇(T) = 0: the gripper waits, still, where the grasp point arrives
  kFree,  ///< q̇(T) free within the limits: the TCP passes the grasp point at T
  /// q̇(T) within the limits and the TCP's linear velocity J_v(q(T)) q̇(T) equal to the vehicle's:
  /// the gripper closes while moving with the grasp point. Its angular velocity stays free: the
  /// docking pose of a 5-joint arm is isolated, so it cannot also hold the grasp frame's attitude
  /// while following the path.
  kMatchVehicle,
};

/// Settings of InterceptionPlanner; defaults in brackets.
struct InterceptionOptions {
  int segments = 24;        ///< transcription segments [24] (see TimeOptimalOptions::segments)
  ArrivalVelocity arrival = ArrivalVelocity::kRest;  ///< [kRest]
  /// Deterministic multi-start seeds (the IK's Halton sequence) for the docking poses along the
  /// path [200] (plus q0): the Levenberg–Marquardt basins of a drifting path's poses are narrow.
  int seeds = 200;
  /// w in the objective T + w ∫|q̈|² dt, s/(rad²/s³) [1e-3]: picks the smoothest of the
  /// trajectories that share the earliest T (on a 5-joint arm the docking pose fixes T).
  double smoothing_weight = 1e-3;
  /// Largest accepted final TCP error against the grasp frame at p(T) [1e-6 m, 1e-6 rad].
  double position_tolerance_m = 1e-6;
  double orientation_tolerance_rad = 1e-6;
  /// kMatchVehicle: largest accepted |J_v(q(T)) q̇(T) − v_vehicle| [1e-6 m/s].
  double velocity_tolerance_mps = 1e-6;
  double tolerance = 1e-7;      ///< Ipopt's tol [1e-7]
  int max_iterations = 500;     ///< Ipopt's max_iter [500] (limited-memory Hessian)
  double limit_margin = 1e-6;   ///< relative shrink of the limits given to Ipopt [1e-6]
};

/// A request: the arm's current state and the vehicle's predicted path.
struct InterceptionInput {
  JointVector q0;             ///< rad (m)
  JointVector v0;             ///< rad/s (m/s); empty means zero
  VehicleMotion vehicle;
  double horizon_s = 20.0;    ///< latest accepted T, s
};

/// What plan() produced.
struct InterceptionOutput {
  MotionResult result = MotionResult::kInvalidInput;
  std::string message;              ///< why, when result != kOk
  double T_s = 0.0;                 ///< interception time
  JointTrajectory trajectory;       ///< from (q0, v0) to the docking pose at T
  JointVector q_dock;               ///< joint positions at T
  Eigen::Vector3d p_dock_m = Eigen::Vector3d::Zero();  ///< p(T), DS frame
  double position_error_m = 0.0;    ///< |p_TCP(q(T)) − p(T)|
  double orientation_error_rad = 0.0;  ///< angle of R_DGᵀ R_TCP(q(T))
  double velocity_error_mps = 0.0;  ///< |v_TCP(T) − v_vehicle| (kMatchVehicle; else |v_TCP(T)|)
  int candidates = 0;               ///< docking poses found on the path within the horizon
  double solve_ms = 0.0;            ///< wall time of plan(), ms
  LimitCheck limits;
};

/// Plans interceptions for one chain. Not thread-safe (owns Ipopt state): one per thread.
class InterceptionPlanner {
 public:
  /// chain must outlive the planner.
  InterceptionPlanner(const KinematicChain& chain, const InterceptionOptions& options = {});
  ~InterceptionPlanner();
  InterceptionPlanner(InterceptionPlanner&&) noexcept;
  InterceptionPlanner& operator=(InterceptionPlanner&&) = delete;

  /// Validates input, finds the docking poses along the vehicle's path within the horizon
  /// (Levenberg–Marquardt from deterministic seeds), and for each, earliest first, solves the
  /// time-optimal transcription with the docking conditions as equality constraints on the final
  /// knot (warm start: the synchronized profile to that pose, stretched to its time). Returns
  /// kOk, kInvalidInput (message names the field), kNoInterception (message says why: no pose
  /// on the path within the horizon, or none the arm can reach in time) or kSolverFailed.
  MotionResult plan(const InterceptionInput& input, InterceptionOutput* output);

  const InterceptionOptions& options() const { return options_; }

 private:
  const KinematicChain& chain_;
  MotionLimits limits_;
  InterceptionOptions options_;
  std::unique_ptr<internal::TranscriptionSolver> solver_;
  std::unique_ptr<DockingPoseSolver> poses_;  // its deterministic seeds and pose utilities
};

}  // namespace dockplan::solver
