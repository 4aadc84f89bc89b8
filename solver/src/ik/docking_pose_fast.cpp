#include "ik/docking_pose_fast.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <ceres/tiny_solver.h>

namespace dockplan::solver::internal {
namespace {

// TinySolver's view of the least-squares docking residual: NR rows, NP = joints + 1 (the s).
template <int NR, int NP>
struct DockingFunction {
  using Scalar = double;
  enum { NUM_RESIDUALS = NR, NUM_PARAMETERS = NP };

  const KinematicChain* chain;
  const DockingTarget* target;

  int NumResiduals() const { return ls_rows(target->mode); }
  int NumParameters() const { return chain->dof() + 1; }
  bool operator()(const double* x, double* r, double* J) const {
    docking_ls_residual(*chain, *target, x, r, J);
    return true;
  }
};

template <typename Vector>
double objective(const Vector& x, const JointVector& reference, const JointVector& weights, int n) {
  double f = 0.0;
  for (int i = 0; i < n; ++i) f += 0.5 * std::pow(weights[i] * (x[i] - reference[i]), 2);
  return f;
}

// Moves x along the solution set to the point nearest the reference: Newton steps on
// min ½‖W(q - q_ref)‖² s.t. the docking constraints, each a KKT solve of the linearised problem
// (exact for the quadratic objective, so few steps). Uses the constraint form, whose rows are
// independent at a docking pose.
template <int NP>
void walk_towards_reference(const KinematicChain& chain, const DockingTarget& target,
                            Eigen::Matrix<double, NP, 1>& x, const JointVector& reference,
                            const JointVector& weights) {
  constexpr int kMaxKkt = kMaxDof + 1 + 6;
  using Kkt = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxKkt, kMaxKkt>;
  using KktVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxKkt, 1>;
  const int n = chain.dof();
  const int N = n + 1;
  const int m = constraint_rows(target);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxDof + 1> J(m, N);
  double g[6];
  Kkt K = Kkt::Zero(N + m, N + m);
  KktVector rhs(N + m);
  for (int iteration = 0; iteration < 20; ++iteration) {
    docking_constraints(chain, target, x.data(), g, J.data());
    K.setZero();
    rhs.setZero();
    for (int i = 0; i < n; ++i) {
      K(i, i) = weights[i] * weights[i];
      // A held joint stays put: its distance from the reference is not the walk's to close.
      rhs[i] = i == target.held_joint ? 0.0 : -K(i, i) * (x[i] - reference[i]);
    }
    K.block(N, 0, m, N) = J;
    K.block(0, N, N, m) = J.transpose();
    for (int k = 0; k < m; ++k) rhs[N + k] = -g[k];
    const KktVector step = K.colPivHouseholderQr().solve(rhs);
    // Near singular configurations the KKT system is ill-conditioned: take the step only as far
    // as it keeps the constraints satisfied and brings q nearer the reference.
    const double before = objective(x, reference, weights, n);
    const double violation = Eigen::Map<const Eigen::VectorXd>(g, m).norm();
    bool accepted = false;
    for (double fraction = 1.0; fraction > 1e-3 && !accepted; fraction *= 0.5) {
      const Eigen::Matrix<double, NP, 1> trial = x + fraction * step.head(N);
      docking_constraints(chain, target, trial.data(), g, nullptr);
      const double trial_violation = Eigen::Map<const Eigen::VectorXd>(g, m).norm();
      if (trial_violation <= std::max(1e-11, violation) &&
          objective(trial, reference, weights, n) <= before) {
        x = trial;
        accepted = true;
      }
    }
    if (!accepted || step.head(N).norm() < 1e-13) break;
  }
}

template <int NR, int NP>
FastSolve solve_fixed(const KinematicChain& chain, const DockingTarget& target,
                      const JointVector& seed, const JointVector& reference,
                      const JointVector& weights, const DockingPoseOptions& options) {
  const int n = chain.dof();
  const DockingFunction<NR, NP> f{&chain, &target};
  Eigen::Matrix<double, NP, 1> x(n + 1);
  x.head(n) = seed.head(n);
  x[n] = nearest_s(chain, target, seed.data());

  ceres::TinySolver<DockingFunction<NR, NP>> solver;
  solver.options.max_num_iterations = options.max_iterations;
  solver.options.cost_threshold = 1e-24;
  solver.options.function_tolerance = 1e-30;
  solver.options.gradient_tolerance = 1e-18;
  solver.options.parameter_tolerance = 1e-15;
  const auto& summary = solver.Solve(f, &x);

  const bool redundant = constraint_rows(target) < n + 1 - target.idle_joints;
  if (redundant && summary.final_cost < 1e-12) {
    walk_towards_reference(chain, target, x, reference, weights);
  }
  FastSolve out;
  out.q = x.head(n);
  out.s = x[n];
  Eigen::Matrix<double, NR, 1> r(f.NumResiduals());
  f(x.data(), r.data(), nullptr);
  out.cost = 0.5 * r.squaredNorm();
  out.iterations = summary.iterations;
  out.converged = std::sqrt(2.0 * out.cost) <= options.tolerance;
  return out;
}

}  // namespace

FastSolve solve_docking_lm(const KinematicChain& chain, const DockingTarget& target,
                           const JointVector& seed, const JointVector& reference,
                           const JointVector& weights, const DockingPoseOptions& options) {
  const bool full = target.mode == OrientationMode::kFull;
  // Fixed sizes up to 7 joints: TinySolver and the KKT walk then keep every matrix on the stack.
  switch (chain.dof()) {
#define DOCKPLAN_FAST_CASE(DOF)                                                                    \
  case DOF:                                                                                        \
    return full ? solve_fixed<kFullLsRows, DOF + 1>(chain, target, seed, reference, weights, options) \
                : solve_fixed<kAxisLsRows, DOF + 1>(chain, target, seed, reference, weights, options);
    DOCKPLAN_FAST_CASE(1)
    DOCKPLAN_FAST_CASE(2)
    DOCKPLAN_FAST_CASE(3)
    DOCKPLAN_FAST_CASE(4)
    DOCKPLAN_FAST_CASE(5)
    DOCKPLAN_FAST_CASE(6)
    DOCKPLAN_FAST_CASE(7)
#undef DOCKPLAN_FAST_CASE
    default:
      return solve_fixed<Eigen::Dynamic, Eigen::Dynamic>(chain, target, seed, reference, weights,
                                                         options);
  }
}

}  // namespace dockplan::solver::internal
