#pragma once
// Time-optimal joint motion by direct transcription and Ipopt: from (q0, q̇0) to (qf, q̇f) for all
// joints together, free final time, per-joint position, velocity and acceleration limits (and
// jerk limits when MotionLimits::jerk is set) that hold at every t (not only at the knots),
// warm-started from the analytic synchronized profile.

#include <memory>
#include <string>

#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {

namespace internal {
class TranscriptionSolver;
}

/// Where the transcription puts its knots.
enum class MeshPolicy {
  /// At every phase switch of the analytic warm start (all joints), the intervals between them
  /// split evenly: the warm start is a feasible point, so T_ipopt <= T* up to the tolerance.
  /// With jerk limits the mesh is uniform instead (the jerk-free switch times say nothing about
  /// the jerk-limited optimum's, and its short intervals make steep jerk rows).
  kProfileAligned,
  /// Evenly spaced: no knowledge of the warm start, within about amax·T²/(4·vmax·N²) of optimal.
  kUniform,
};

/// Which variables the transcription gives Ipopt (the scheme, its mesh and limits are the same).
enum class Formulation {
  /// T and the segment accelerations only; the knot states are eliminated (they are polynomial in
  /// T and linear in the accelerations), position rows only for joints that need them. About a
  /// third of the KKT rows of kFullState, and several times faster per solve.
  kCondensed,
  /// T, the segment durations, the knot states and the accelerations, the dynamics as equality
  /// rows: the formulation interception and preparation use (their rows read the knot states).
  kFullState,
};

/// Settings of TimeOptimalMotion; defaults in brackets.
struct TimeOptimalOptions {
  /// Segments of the transcription [16], each with one constant acceleration per joint (one
  /// constant jerk with jerk limits). With kProfileAligned at least the number of the warm
  /// start's phase intervals (<= 2·dof + 1).
  int segments = 16;
  /// Knot placement [kProfileAligned].
  MeshPolicy mesh = MeshPolicy::kProfileAligned;
  /// Variables given to Ipopt [kCondensed].
  Formulation formulation = Formulation::kCondensed;
  /// Ipopt's tol (overall optimality) [1e-6].
  double tolerance = 1e-6;
  /// Ipopt's constr_viol_tol [1e-9]: bounds the dynamics residual and so the final-state error.
  double constraint_tolerance = 1e-9;
  /// Ipopt's max_iter [300].
  int max_iterations = 300;
  /// Relative shrink of the velocity, acceleration and position limits given to Ipopt [1e-6], so
  /// the trajectory rebuilt from the solver's accelerations keeps the true limits despite the
  /// solver's round-off.
  double limit_margin = 1e-6;
  /// Longest accepted duration, s [1000].
  double max_duration_s = 1000.0;
};

/// What a solve produced.
struct MotionOutput {
  MotionResult result = MotionResult::kInvalidInput;
  std::string message;        ///< why, when result != kOk
  double duration_s = 0.0;    ///< T from Ipopt, s
  double analytic_s = 0.0;    ///< T* of the synchronized profile (to rest), the warm start
  double solve_ms = 0.0;      ///< wall time of the Ipopt solve, ms
  int iterations = 0;         ///< Ipopt iterations, summed over its solves
  int solves = 0;             ///< Ipopt solves (kCondensed: one more per joint that needed
                              ///< position rows)
  JointTrajectory trajectory; ///< sample() gives (q, q̇, q̈) at any t
  LimitCheck limits;          ///< dense check of the returned trajectory
};

/// Solves time-optimal motions of one chain's limits. Not thread-safe (it owns an Ipopt
/// application): one instance per thread.
class TimeOptimalMotion {
 public:
  explicit TimeOptimalMotion(MotionLimits limits, const TimeOptimalOptions& options = {});
  ~TimeOptimalMotion();
  TimeOptimalMotion(TimeOptimalMotion&&) noexcept;
  TimeOptimalMotion& operator=(TimeOptimalMotion&&) noexcept;

  /// Validates input (errors name the field, the joint and the value), warm-starts from the
  /// synchronized profile and solves. With jerk limits the accelerations are piecewise linear,
  /// zero at both ends (kCondensed only); the analytic T* then stays a lower bound. kOk only when Ipopt converged and the dense limit check of
  /// the trajectory passed.
  MotionResult solve(const MotionInput& input, MotionOutput* output);

  const MotionLimits& limits() const { return limits_; }
  const TimeOptimalOptions& options() const { return options_; }

 private:
  MotionLimits limits_;
  TimeOptimalOptions options_;
  std::unique_ptr<internal::TranscriptionSolver> solver_;
};

}  // namespace dockplan::solver
