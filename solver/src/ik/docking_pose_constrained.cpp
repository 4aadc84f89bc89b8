#include "ik/docking_pose_constrained.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <IpTNLP.hpp>

#include "ipopt_application.hpp"

namespace dockplan::solver::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's "infinite" bound (nlp_lower/upper_bound_inf default ±1e19).
constexpr Number kInfinity = 2e19;

class DockingNlp : public Ipopt::TNLP {
 public:
  DockingNlp(const KinematicChain& chain, const ClearanceModel* clearance,
             const DockingTarget& target, const JointVector& seed, const JointVector& reference,
             const JointVector& weights, double clearance_m)
      : chain_(chain), clearance_(clearance), target_(target), seed_(seed),
        reference_(reference), weights_(weights), clearance_m_(clearance_m),
        rows_(constraint_rows(target)),
        pairs_(clearance ? static_cast<int>(clearance->pairs().size()) : 0) {}

  ConstrainedSolve result;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = chain_.dof() + 1;
    m = rows_ + pairs_;
    nnz_jac_g = rows_ * n + pairs_ * chain_.dof();
    nnz_h_lag = n * (n + 1) / 2;  // dense lower triangle
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i + 1 < n; ++i) {
      const JointLimits& l = chain_.joint(i).limits;
      x_l[i] = std::isfinite(l.lower) ? l.lower : -kInfinity;
      x_u[i] = std::isfinite(l.upper) ? l.upper : kInfinity;
    }
    // Equal bounds make Ipopt treat the held joint as a parameter (fixed_variable_treatment).
    if (target_.held_joint >= 0) x_l[target_.held_joint] = x_u[target_.held_joint] = seed_[target_.held_joint];
    x_l[n - 1] = -kInfinity;  // s is free along the path
    x_u[n - 1] = kInfinity;
    for (Index k = 0; k < m; ++k) {
      const bool docking = k < rows_;
      g_l[k] = docking ? 0.0 : clearance_m_;
      g_u[k] = docking ? 0.0 : kInfinity;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) return false;
    for (Index i = 0; i + 1 < n; ++i) {
      const JointLimits& l = chain_.joint(i).limits;
      x[i] = i == target_.held_joint ? seed_[i] : std::min(std::max(seed_[i], l.lower), l.upper);
    }
    x[n - 1] = nearest_s(chain_, target_, x);
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = 0.0;
    for (Index i = 0; i + 1 < n; ++i) {
      const double e = weights_[i] * (x[i] - reference_[i]);
      f += 0.5 * e * e;
    }
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    for (Index i = 0; i + 1 < n; ++i) grad[i] = weights_[i] * weights_[i] * (x[i] - reference_[i]);
    grad[n - 1] = 0.0;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    docking_constraints(chain_, target_, x, g, nullptr);
    if (pairs_ > 0) {
      clearance_->pair_distances(x, &distances_, exact_below_m());
      for (int k = 0; k < pairs_; ++k) g[rows_ + k] = distances_[k].distance_m;
    }
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    const Index dof = n - 1;
    if (values == nullptr) {
      Index e = 0;
      for (Index r = 0; r < rows_; ++r) {
        for (Index c = 0; c < n; ++c, ++e) {
          rows[e] = r;
          cols[e] = c;
        }
      }
      for (Index k = 0; k < pairs_; ++k) {
        for (Index c = 0; c < dof; ++c, ++e) {
          rows[e] = rows_ + k;
          cols[e] = c;
        }
      }
      return true;
    }
    double g[6];
    jacobian_.resize(static_cast<std::size_t>(rows_ * n));
    docking_constraints(chain_, target_, x, g, jacobian_.data());  // column-major rows_ x n
    Index e = 0;
    for (Index row = 0; row < rows_; ++row) {
      for (Index c = 0; c < n; ++c) values[e++] = jacobian_[static_cast<std::size_t>(c * rows_ + row)];
    }
    if (pairs_ > 0) {
      clearance_->pair_distances(x, &distances_, exact_below_m());
      for (Index k = 0; k < pairs_; ++k, e += dof) {
        clearance_->distance_gradient(x, distances_[k], values + e);
      }
    }
    return true;
  }

  // Hessian of the Lagrangian: the objective's is diagonal; the constraints' comes from central
  // differences of the exact gradient Jᵀλ (2n Jacobian evaluations, ~µs), which gives Ipopt
  // Newton steps instead of quasi-Newton ones at a small cost.
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      Index e = 0;
      for (Index r = 0; r < n; ++r) {
        for (Index c = 0; c <= r; ++c, ++e) {
          rows[e] = r;
          cols[e] = c;
        }
      }
      return true;
    }
    constexpr double h = 1e-6;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof + 1, kMaxDof + 1> A(n, n);
    JointVector xp(n), xm(n);
    for (Index c = 0; c < n; ++c) {
      for (Index i = 0; i < n; ++i) xp[i] = xm[i] = x[i];
      xp[c] += h;
      xm[c] -= h;
      A.col(c) = (lagrangian_gradient(xp.data(), m, lambda) - lagrangian_gradient(xm.data(), m, lambda)) /
                 (2 * h);
    }
    Index e = 0;
    for (Index r = 0; r < n; ++r) {
      for (Index c = 0; c <= r; ++c, ++e) {
        values[e] = 0.5 * (A(r, c) + A(c, r));
        if (r == c && r + 1 < n) values[e] += obj_factor * weights_[r] * weights_[r];
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result.q = JointVector(n - 1);
    for (Index i = 0; i + 1 < n; ++i) result.q[i] = x[i];
    result.s = x[n - 1];
    result.solved = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  }

 private:
  // Σ_k λ_k ∇g_k(x): the constraints' part of the Lagrangian gradient.
  JointVector lagrangian_gradient(const double* x, Index m, const Number* lambda) {
    const int n = chain_.dof() + 1;
    double g[6];
    jacobian_.resize(static_cast<std::size_t>(rows_ * n));
    docking_constraints(chain_, target_, x, g, jacobian_.data());
    JointVector out = JointVector::Zero(n);
    for (int c = 0; c < n; ++c) {
      for (int r = 0; r < rows_; ++r) out[c] += lambda[r] * jacobian_[static_cast<std::size_t>(c * rows_ + r)];
    }
    if (pairs_ > 0 && m > rows_) {
      clearance_->pair_distances(x, &distances_, exact_below_m());
      double gradient[kMaxDof];
      for (int k = 0; k < pairs_; ++k) {
        clearance_->distance_gradient(x, distances_[k], gradient);
        for (int c = 0; c + 1 < n; ++c) out[c] += lambda[rows_ + k] * gradient[c];
      }
    }
    return out;
  }
  // Pairs farther apart than this need only their capsule bound (10x cheaper, still a lower
  // bound with an exact derivative): they are far from active.
  double exact_below_m() const { return clearance_m_ + 0.05; }

  const KinematicChain& chain_;
  const ClearanceModel* clearance_;
  const DockingTarget& target_;
  const JointVector& seed_;
  const JointVector& reference_;
  const JointVector& weights_;
  double clearance_m_;
  int rows_;
  int pairs_;
  std::vector<PairDistance> distances_;
  std::vector<double> jacobian_;
};

void set_options(Ipopt::OptionsList& o) {
  o.SetNumericValue("tol", 1e-10);
  o.SetNumericValue("constr_viol_tol", 1e-11);
  o.SetIntegerValue("max_iter", 200);
  o.SetNumericValue("bound_push", 1e-8);
  o.SetNumericValue("bound_frac", 1e-8);
  // Ipopt relaxes every bound by 1e-8 by default, the docking equalities and the joint limits
  // alike: a pose it ends at a limit then misses the docking tolerance (1e-9) and lies a hair
  // beyond the limit, where the LM polish, which knows no limits, cannot bring it back.
  o.SetNumericValue("bound_relax_factor", 0.0);
  // Monotone barrier from a small μ: the seed is usually near a solution, and the adaptive
  // strategy's extra linear solves cost more than they save on a problem this small.
  o.SetStringValue("mu_strategy", "monotone");
  o.SetNumericValue("mu_init", 1e-2);
}

}  // namespace

ConstrainedSolve solve_docking_ipopt(const KinematicChain& chain, const ClearanceModel* clearance,
                                     const DockingTarget& target, const JointVector& seed,
                                     const JointVector& reference, const JointVector& weights,
                                     const DockingPoseOptions& options) {
  Ipopt::SmartPtr<DockingNlp> nlp =
      new DockingNlp(chain, clearance, target, seed, reference, weights, options.clearance_m);
  // One session per thread (the solver is shared between threads; the session's lock serialises
  // the solves anyway). Its destructor, at thread exit, takes the lock like every other use.
  thread_local IpoptSession session(set_options);
  const IpoptRun run = session.optimize(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)));
  ConstrainedSolve result = nlp->result;
  result.status = static_cast<int>(run.status);
  result.outcome = run.outcome;
  // finalize_solution is not called when Ipopt fails before iterating: the status decides.
  result.solved = result.solved && result.outcome == IpoptOutcome::kSolved;
  return result;
}

}  // namespace dockplan::solver::internal
