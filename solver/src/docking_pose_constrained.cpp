#include "docking_pose_constrained.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "ipopt_mutex.hpp"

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
        rows_(constraint_rows(target.mode)),
        pairs_(clearance ? static_cast<int>(clearance->pairs().size()) : 0) {}

  ConstrainedSolve result;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = chain_.dof() + 1;
    m = rows_ + pairs_;
    nnz_jac_g = rows_ * n + pairs_ * chain_.dof();
    nnz_h_lag = 0;  // limited-memory Hessian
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
      x[i] = std::min(std::max(seed_[i], l.lower), l.upper);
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
      clearance_->pair_distances(x, &distances_);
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
      clearance_->pair_distances(x, &distances_);
      for (Index k = 0; k < pairs_; ++k, e += dof) {
        clearance_->distance_gradient(x, distances_[k], values + e);
      }
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*,
              Index*, Number*) override {
    return false;  // limited-memory quasi-Newton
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

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_application() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-11);
  app->Options()->SetIntegerValue("max_iter", 200);
  app->Options()->SetNumericValue("bound_push", 1e-8);
  app->Options()->SetNumericValue("bound_frac", 1e-8);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Initialize();
  return app;
}

}  // namespace

ConstrainedSolve solve_docking_ipopt(const KinematicChain& chain, const ClearanceModel* clearance,
                                     const DockingTarget& target, const JointVector& seed,
                                     const JointVector& reference, const JointVector& weights,
                                     const DockingPoseOptions& options) {
  Ipopt::SmartPtr<DockingNlp> nlp =
      new DockingNlp(chain, clearance, target, seed, reference, weights, options.clearance_m);
  // MUMPS, Ipopt's only linear solver in Debian, keeps global state: one solve at a time.
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  thread_local Ipopt::SmartPtr<Ipopt::IpoptApplication> app = make_application();
  app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  return nlp->result;
}

}  // namespace dockplan::solver::internal
