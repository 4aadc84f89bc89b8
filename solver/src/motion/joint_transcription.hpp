#pragma once
// Private to solver/: the direct transcription every Ipopt joint-motion planner shares.
//
// Scheme: N segments with durations h_k = σ_k T (fixed fractions σ_k, free final time T), state
// (q_k, q̇_k) at each knot, one constant acceleration a_k per segment; the dynamics are the exact
// integrals of constant acceleration. Limits then hold at every t by construction: |q̇| is linear
// in a segment, so knot bounds cover it; q is a quadratic whose Bézier control points are q_k,
// q_k + h_k q̇_k / 2 and q_{k+1}, so bounding the middle one (convex hull) covers the segment.
//
// Two formulations of that one scheme:
// - full state: variables T, h_k, (q_k, q̇_k) and a_k, the dynamics as equality rows. Terminal
//   and knot rows read q_N, q̇_N and q_k directly, and the KKT matrix stays banded.
// - condensed (point to point only: fixed q_N and q̇_N, no terminal, knot or smoothing term):
//   the knot states are eliminated, q̇_k = q̇_0 + T Σ_{j<k} σ_j a_j and
//   q_k = q_0 + q̇_0 T τ_k + T² Σ_{j<k} σ_j (τ_k − τ_j − σ_j/2) a_j, leaving T and the
//   accelerations (simple bounds) with 2·dof end rows and the knot velocity rows. MUMPS' cost per
//   factorisation is mostly per front and per call, not per nonzero: this system has about a
//   third of the rows and a handful of fronts, which is what makes a warm-started solve cheap.
//   Rows go only where a limit can bind: knot velocity rows for joints that move, start or end
//   fast enough to reach their velocity limit, position rows (the Bézier hull) for none. A joint
//   whose solution leaves a limit it had no rows for (checked exactly: knot velocities, segment
//   extremes of position) gets them and the problem solves again; the limits never rest on the
//   guess. Problems are put in a canonical joint order by the rows they carry, so the handful of
//   shapes that occur each keep an Ipopt application with its structures (ReOptimizeTNLP).

#include <memory>

#include <Eigen/Core>

#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {
class SynchronizedProfile;
}

namespace dockplan::solver::internal {

/// Nonlinear equality or inequality rows on the final knot's (q_N, q̇_N) and T.
class TerminalConstraint {
 public:
  virtual ~TerminalConstraint() = default;
  virtual int rows() const = 0;
  virtual void bounds(double* lower, double* upper) const = 0;
  virtual void evaluate(const double* q, const double* v, double T, double* g) const = 0;
  /// Row-major rows x dof blocks dq and dv, and rows values dT.
  virtual void jacobian(const double* q, const double* v, double T, double* dq, double* dv,
                        double* dT) const = 0;
};

/// Rows on the positions of every knot after the first (e.g. clearance).
class KnotConstraint {
 public:
  virtual ~KnotConstraint() = default;
  virtual int rows() const = 0;
  virtual void bounds(double* lower, double* upper) const = 0;
  virtual void evaluate(const double* q, double* g) const = 0;
  /// Row-major rows x dof.
  virtual void jacobian(const double* q, double* dq) const = 0;
};

/// One transcription to solve. Pointers must outlive solve().
struct TranscriptionProblem {
  const MotionLimits* limits = nullptr;
  Eigen::VectorXd fractions;  ///< σ_k, sum 1
  double limit_margin = 1e-6;  ///< relative shrink of velocity, acceleration and position limits
  JointVector q0, v0;
  bool fix_final_q = true;  ///< q_N = qf (else left to the terminal constraint)
  bool fix_final_v = true;  ///< q̇_N = vf (else free within the velocity limit)
  JointVector qf, vf;
  const TerminalConstraint* terminal = nullptr;
  const KnotConstraint* knot = nullptr;
  double T_min = 1e-3;
  double T_max = 1e3;
  double smoothing_weight = 0.0;  ///< w in the objective T + w ∫ |q̈|² dt
  /// Use the condensed formulation when the problem allows it (see above) [true].
  bool condense = true;
  /// Piecewise-linear accelerations (zero at both ends) under limits->jerk() [false]; condensed
  /// formulation only (solve() throws std::invalid_argument otherwise).
  bool jerk_limited = false;
  /// Warm start: duration and the state at each knot (dof x N+1).
  double T_start = 1.0;
  Eigen::MatrixXd q_start, v_start;
};

struct TranscriptionSolution {
  bool converged = false;
  int ipopt_status = 0;
  int iterations = 0;
  double T = 0.0;
  JointTrajectory trajectory;  ///< rebuilt from q0, v0 and the accelerations: continuous
  JointVector q_final;         ///< the solver's final knot (before rebuilding)
  bool condensed = false;      ///< solved in the condensed formulation
  int solves = 0;              ///< Ipopt runs (condensed: 1 + re-solves with more rows)
  int position_rows_joints = 0;  ///< condensed: joints that carried position rows
};

/// Owns configured Ipopt sessions (ipopt_application.hpp: each use, its destruction included,
/// holds the process's Ipopt lock) and solves problems with them. Not thread-safe: one owner
/// thread at a time.
class TranscriptionSolver {
 public:
  struct Settings {
    double tolerance = 1e-6;
    double constraint_tolerance = 1e-9;
    int max_iterations = 300;
    /// true: the exact Hessian of the dynamics and objective, plus central differences of the
    /// exact Jacobians of terminal and knot rows; false: Ipopt's limited-memory approximation.
    bool exact_hessian = true;
  };
  explicit TranscriptionSolver(const Settings& settings);
  ~TranscriptionSolver();
  TranscriptionSolver(const TranscriptionSolver&) = delete;
  TranscriptionSolver& operator=(const TranscriptionSolver&) = delete;

  TranscriptionSolution solve(const TranscriptionProblem& problem);

  /// Whether solve() would use the condensed formulation for this problem.
  static bool condensable(const TranscriptionProblem& problem);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Uniform fractions σ_k = 1/N.
Eigen::VectorXd uniform_fractions(int segments);

/// Fractions whose knots include every phase switch of every joint of the analytic profile, each
/// interval between switches split evenly so that the total is max(segments, intervals). The
/// profile itself is then a point of the transcription, so the solver can only improve on it.
Eigen::VectorXd profile_fractions(const SynchronizedProfile& profile, int segments);

/// Sets problem->T_start and the knot states from the analytic profile at problem->fractions.
void warm_start(const SynchronizedProfile& profile, TranscriptionProblem* problem);

}  // namespace dockplan::solver::internal
