#include "joint_transcription.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "dockplan/solver/synchronized_profile.hpp"
#include "ipopt_mutex.hpp"

namespace dockplan::solver::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's "no bound" (nlp_lower_bound_inf / nlp_upper_bound_inf default to ∓1e19).
constexpr double kInfinity = 2e19;

double finite_or_inf(double x) { return std::isfinite(x) ? x : std::copysign(kInfinity, x); }

// Variable layout: x = [T, (q_k, v_k) for k = 0..N, a_k for k = 0..N-1, h_k for k = 0..N-1].
// Each segment has its own duration h_k, tied to its neighbour by σ_{k+1} h_k = σ_k h_{k+1} and
// to T by σ_{N-1} T = h_{N-1}: every row then touches one segment only, the KKT matrix stays
// banded, and the sparse factorisation costs O(N) instead of filling in along a dense T column.
// Rows per segment k and joint i: velocity dynamics, position dynamics, Bézier middle point; then
// the N - 1 chain rows and the T row, then the terminal rows, then the knot rows of knots 1..N.
class TranscriptionNlp : public Ipopt::TNLP {
 public:
  TranscriptionNlp(const TranscriptionProblem& p, bool exact_hessian)
      : exact_hessian_(exact_hessian), n_(p.limits->dof()),
        N_(static_cast<int>(p.fractions.size())),
        terminal_rows_(p.terminal != nullptr ? p.terminal->rows() : 0),
        knot_rows_(p.knot != nullptr ? p.knot->rows() : 0),
        fix_final_q_(p.fix_final_q), fix_final_v_(p.fix_final_v),
        scratch_(static_cast<std::size_t>(std::max(terminal_rows_, knot_rows_) * (2 * n_ + 1))) {}

  // Same sparsity and the same fixed variables: Ipopt may reuse its structures (ReOptimizeTNLP).
  bool same_structure(const TranscriptionProblem& p) const {
    return p.limits->dof() == n_ && static_cast<int>(p.fractions.size()) == N_ &&
           (p.terminal != nullptr ? p.terminal->rows() : 0) == terminal_rows_ &&
           (p.knot != nullptr ? p.knot->rows() : 0) == knot_rows_ &&
           p.fix_final_q == fix_final_q_ && p.fix_final_v == fix_final_v_;
  }
  void attach(const TranscriptionProblem* p, TranscriptionSolution* out) {
    problem_ = p;
    out_ = out;
  }

  Index iq(int k, int i) const { return 1 + k * 2 * n_ + i; }
  Index iv(int k, int i) const { return 1 + k * 2 * n_ + n_ + i; }
  Index ia(int k, int i) const { return 1 + (N_ + 1) * 2 * n_ + k * n_ + i; }
  Index ih(int k) const { return 1 + (N_ + 1) * 2 * n_ + N_ * n_ + k; }
  Index variables() const { return 1 + (N_ + 1) * 2 * n_ + N_ * n_ + N_; }
  Index dynamics_rows() const { return 3 * n_ * N_; }
  Index time_row0() const { return dynamics_rows(); }
  Index terminal_row0() const { return dynamics_rows() + N_; }
  Index knot_row0() const { return terminal_row0() + terminal_rows_; }
  Index constraints() const { return knot_row0() + N_ * knot_rows_; }
  Index terminal_nonzeros() const { return terminal_rows_ * (2 * n_ + 1); }
  // Variables the terminal rows read: T, q_N, v_N.
  int terminal_width() const { return 2 * n_ + 1; }
  Index terminal_variable(int j) const { return j == 0 ? 0 : (j <= n_ ? iq(N_, j - 1) : iv(N_, j - n_ - 1)); }
  Index dynamics_hessian_nonzeros() const { return N_ * (3 * n_ + 1); }
  Index terminal_hessian_nonzeros() const {
    return terminal_rows_ > 0 ? terminal_width() * (terminal_width() + 1) / 2 : 0;
  }
  Index knot_hessian_nonzeros() const { return knot_rows_ > 0 ? N_ * n_ * (n_ + 1) / 2 : 0; }
  Index hessian_nonzeros() const {
    return dynamics_hessian_nonzeros() + terminal_hessian_nonzeros() + knot_hessian_nonzeros();
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = variables();
    m = constraints();
    nnz_jac_g = 12 * n_ * N_ + 2 * N_ + terminal_nonzeros() + N_ * knot_rows_ * n_;
    nnz_h_lag = exact_hessian_ ? hessian_nonzeros() : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l,
                       Number* g_u) override {
    const MotionLimits& L = *problem_->limits;
    const double shrink = 1.0 - problem_->limit_margin;
    x_l[0] = problem_->T_min;
    x_u[0] = problem_->T_max;
    for (int k = 0; k < N_; ++k) {
      x_l[ih(k)] = problem_->fractions[k] * problem_->T_min;
      x_u[ih(k)] = problem_->fractions[k] * problem_->T_max;
      g_l[time_row0() + k] = g_u[time_row0() + k] = 0.0;
    }
    for (int i = 0; i < n_; ++i) {
      const double span = L.upper[i] - L.lower[i];
      const double inset = std::isfinite(span) ? 0.5 * problem_->limit_margin * span : 0.0;
      const double lo = finite_or_inf(L.lower[i] + inset), hi = finite_or_inf(L.upper[i] - inset);
      for (int k = 0; k <= N_; ++k) {
        x_l[iq(k, i)] = lo;
        x_u[iq(k, i)] = hi;
        x_l[iv(k, i)] = -L.velocity[i] * shrink;
        x_u[iv(k, i)] = L.velocity[i] * shrink;
      }
      for (int k = 0; k < N_; ++k) {
        x_l[ia(k, i)] = -L.acceleration[i] * shrink;
        x_u[ia(k, i)] = L.acceleration[i] * shrink;
        const Index r = 3 * n_ * k;
        g_l[r + i] = g_u[r + i] = 0.0;
        g_l[r + n_ + i] = g_u[r + n_ + i] = 0.0;
        g_l[r + 2 * n_ + i] = lo;
        g_u[r + 2 * n_ + i] = hi;
      }
      // The start is given; so is the end unless the terminal rows decide it.
      x_l[iq(0, i)] = x_u[iq(0, i)] = problem_->q0[i];
      x_l[iv(0, i)] = x_u[iv(0, i)] = problem_->v0[i];
      if (problem_->fix_final_q) x_l[iq(N_, i)] = x_u[iq(N_, i)] = problem_->qf[i];
      if (problem_->fix_final_v) x_l[iv(N_, i)] = x_u[iv(N_, i)] = problem_->vf[i];
    }
    if (problem_->terminal != nullptr) problem_->terminal->bounds(g_l + terminal_row0(), g_u + terminal_row0());
    for (int k = 0; k < N_; ++k) {
      if (problem_->knot != nullptr) {
        problem_->knot->bounds(g_l + knot_row0() + k * knot_rows_, g_u + knot_row0() + k * knot_rows_);
      }
    }
    return true;
  }

  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    x[0] = problem_->T_start;
    for (int k = 0; k <= N_; ++k) {
      for (int i = 0; i < n_; ++i) {
        x[iq(k, i)] = problem_->q_start(i, k);
        x[iv(k, i)] = problem_->v_start(i, k);
      }
    }
    for (int k = 0; k < N_; ++k) {
      const double h = problem_->fractions[k] * problem_->T_start;
      x[ih(k)] = h;
      for (int i = 0; i < n_; ++i) {
        x[ia(k, i)] = (problem_->v_start(i, k + 1) - problem_->v_start(i, k)) / h;
      }
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = x[0];
    if (problem_->smoothing_weight > 0.0) f += problem_->smoothing_weight * integrated_squares(x);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    grad[0] = 1.0;
    const double w = problem_->smoothing_weight;
    if (w > 0.0) {
      for (int k = 0; k < N_; ++k) {
        for (int i = 0; i < n_; ++i) {
          const double a = x[ia(k, i)];
          grad[ih(k)] += w * a * a;
          grad[ia(k, i)] = 2.0 * w * x[ih(k)] * a;
        }
      }
    }
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    for (int k = 0; k < N_; ++k) {
      const double h = x[ih(k)];
      const Index r = 3 * n_ * k;
      for (int i = 0; i < n_; ++i) {
        const double q = x[iq(k, i)], v = x[iv(k, i)], a = x[ia(k, i)];
        g[r + i] = x[iv(k + 1, i)] - v - h * a;
        g[r + n_ + i] = x[iq(k + 1, i)] - q - h * v - 0.5 * h * h * a;
        g[r + 2 * n_ + i] = q + 0.5 * h * v;
      }
    }
    for (int k = 0; k + 1 < N_; ++k) {
      g[time_row0() + k] = problem_->fractions[k + 1] * x[ih(k)] - problem_->fractions[k] * x[ih(k + 1)];
    }
    g[time_row0() + N_ - 1] = problem_->fractions[N_ - 1] * x[0] - x[ih(N_ - 1)];
    if (problem_->terminal != nullptr) {
      problem_->terminal->evaluate(x + iq(N_, 0), x + iv(N_, 0), x[0], g + terminal_row0());
    }
    for (int k = 1; k <= N_ && problem_->knot != nullptr; ++k) {
      problem_->knot->evaluate(x + iq(k, 0), g + knot_row0() + (k - 1) * knot_rows_);
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col,
                  Number* values) override {
    if (values == nullptr) {
      jacobian_structure(row, col);
    } else {
      jacobian_values(x, values);
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* row, Index* col, Number* values) override {
    if (values == nullptr) {
      hessian_structure(row, col);
    } else {
      hessian_values(x, obj_factor, lambda, values);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_->converged = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    Eigen::VectorXd knots(N_ + 1);
    knots[0] = 0.0;
    for (int k = 0; k < N_; ++k) knots[k + 1] = knots[k] + x[ih(k)];
    out_->T = knots[N_];
    Eigen::MatrixXd a(n_, N_);
    for (int k = 0; k < N_; ++k) {
      for (int i = 0; i < n_; ++i) a(i, k) = x[ia(k, i)];
    }
    out_->q_final.resize(n_);
    for (int i = 0; i < n_; ++i) out_->q_final[i] = x[iq(N_, i)];
    out_->trajectory = JointTrajectory(std::move(knots), problem_->q0, problem_->v0, std::move(a));
  }

 private:
  // Σ_k h_k Σ_i a_ki² = ∫ |q̈|² dt.
  double integrated_squares(const Number* x) const {
    double sum = 0.0;
    for (int k = 0; k < N_; ++k) {
      for (int i = 0; i < n_; ++i) sum += x[ih(k)] * x[ia(k, i)] * x[ia(k, i)];
    }
    return sum;
  }

  void jacobian_structure(Index* row, Index* col) const {
    Index e = 0;
    const auto put = [&](Index r, Index c) { row[e] = r, col[e] = c, ++e; };
    for (int k = 0; k < N_; ++k) {
      const Index r = 3 * n_ * k;
      for (int i = 0; i < n_; ++i) {
        put(r + i, iv(k + 1, i)), put(r + i, iv(k, i)), put(r + i, ia(k, i)), put(r + i, ih(k));
        const Index rp = r + n_ + i;
        put(rp, iq(k + 1, i)), put(rp, iq(k, i)), put(rp, iv(k, i)), put(rp, ia(k, i)),
            put(rp, ih(k));
        const Index rb = r + 2 * n_ + i;
        put(rb, iq(k, i)), put(rb, iv(k, i)), put(rb, ih(k));
      }
    }
    for (int k = 0; k + 1 < N_; ++k) put(time_row0() + k, ih(k)), put(time_row0() + k, ih(k + 1));
    put(time_row0() + N_ - 1, 0), put(time_row0() + N_ - 1, ih(N_ - 1));
    for (int t = 0; t < terminal_rows_; ++t) {
      for (int i = 0; i < n_; ++i) put(terminal_row0() + t, iq(N_, i));
      for (int i = 0; i < n_; ++i) put(terminal_row0() + t, iv(N_, i));
      put(terminal_row0() + t, 0);
    }
    for (int k = 1; k <= N_; ++k) {
      for (int c = 0; c < knot_rows_; ++c) {
        for (int i = 0; i < n_; ++i) put(knot_row0() + (k - 1) * knot_rows_ + c, iq(k, i));
      }
    }
  }

  void jacobian_values(const Number* x, Number* values) {
    Index e = 0;
    for (int k = 0; k < N_; ++k) {
      const double h = x[ih(k)];
      for (int i = 0; i < n_; ++i) {
        const double v = x[iv(k, i)], a = x[ia(k, i)];
        const double row_vel[4] = {1.0, -1.0, -h, -a};
        const double row_pos[5] = {1.0, -1.0, -h, -0.5 * h * h, -v - h * a};
        const double row_bez[3] = {1.0, 0.5 * h, 0.5 * v};
        for (double d : row_vel) values[e++] = d;
        for (double d : row_pos) values[e++] = d;
        for (double d : row_bez) values[e++] = d;
      }
    }
    for (int k = 0; k + 1 < N_; ++k) {
      values[e++] = problem_->fractions[k + 1];
      values[e++] = -problem_->fractions[k];
    }
    values[e++] = problem_->fractions[N_ - 1];
    values[e++] = -1.0;
    if (problem_->terminal != nullptr) {
      double* dq = scratch_.data();
      double* dv = dq + terminal_rows_ * n_;
      double* dT = dv + terminal_rows_ * n_;
      problem_->terminal->jacobian(x + iq(N_, 0), x + iv(N_, 0), x[0], dq, dv, dT);
      for (int t = 0; t < terminal_rows_; ++t) {
        for (int i = 0; i < n_; ++i) values[e++] = dq[t * n_ + i];
        for (int i = 0; i < n_; ++i) values[e++] = dv[t * n_ + i];
        values[e++] = dT[t];
      }
    }
    for (int k = 1; k <= N_ && problem_->knot != nullptr; ++k) {
      problem_->knot->jacobian(x + iq(k, 0), values + e);
      e += knot_rows_ * n_;
    }
  }

  // Lower triangle (h_k has a larger index than v_k and a_k). Per segment: (h,h), then per
  // joint (h,v), (h,a), (a,a).
  void hessian_structure(Index* row, Index* col) const {
    Index e = 0;
    for (int a = 0; a < terminal_width() && terminal_rows_ > 0; ++a) {
      for (int b = 0; b <= a; ++b) {
        const Index va = terminal_variable(a), vb = terminal_variable(b);
        row[e] = std::max(va, vb), col[e] = std::min(va, vb), ++e;
      }
    }
    for (int k = 1; k <= N_ && knot_rows_ > 0; ++k) {
      for (int a = 0; a < n_; ++a) {
        for (int b = 0; b <= a; ++b) row[e] = iq(k, a), col[e] = iq(k, b), ++e;
      }
    }
    for (int k = 0; k < N_; ++k) {
      row[e] = ih(k), col[e] = ih(k), ++e;
      for (int i = 0; i < n_; ++i) {
        row[e] = ih(k), col[e] = iv(k, i), ++e;
        row[e] = ih(k), col[e] = ia(k, i), ++e;
        row[e] = ia(k, i), col[e] = ia(k, i), ++e;
      }
    }
  }

  // The terminal and knot rows give exact first derivatives only: their part of the Hessian is
  // the central difference of those exact Jacobians (error O(δ²), far below Ipopt's tolerance).
  void terminal_hessian(const Number* x, const Number* lambda, Number* values) {
    const int w = terminal_width();
    const Number* l = lambda + terminal_row0();
    std::vector<double> z(static_cast<std::size_t>(w)), plus(z.size()), minus(z.size());
    std::vector<double> H(z.size() * z.size());
    for (int j = 0; j < w; ++j) z[static_cast<std::size_t>(j)] = x[terminal_variable(j)];
    for (int j = 0; j < w; ++j) {
      const double step = 1e-6 * std::max(1.0, std::abs(z[static_cast<std::size_t>(j)]));
      std::vector<double> zp = z, zm = z;
      zp[static_cast<std::size_t>(j)] += step;
      zm[static_cast<std::size_t>(j)] -= step;
      weighted_terminal_gradient(zp.data(), l, plus.data());
      weighted_terminal_gradient(zm.data(), l, minus.data());
      for (int i = 0; i < w; ++i) {
        H[static_cast<std::size_t>(i * w + j)] =
            (plus[static_cast<std::size_t>(i)] - minus[static_cast<std::size_t>(i)]) / (2.0 * step);
      }
    }
    Index e = 0;
    for (int a = 0; a < w; ++a) {
      for (int b = 0; b <= a; ++b) {
        values[e++] = 0.5 * (H[static_cast<std::size_t>(a * w + b)] + H[static_cast<std::size_t>(b * w + a)]);
      }
    }
  }

  // Σ_r λ_r ∇g_r over (T, q_N, v_N) at z.
  void weighted_terminal_gradient(const double* z, const Number* l, double* out) {
    const int w = terminal_width();
    double* dq = scratch_.data();
    double* dv = dq + terminal_rows_ * n_;
    double* dT = dv + terminal_rows_ * n_;
    problem_->terminal->jacobian(z + 1, z + 1 + n_, z[0], dq, dv, dT);
    std::fill(out, out + w, 0.0);
    for (int r = 0; r < terminal_rows_; ++r) {
      out[0] += l[r] * dT[r];
      for (int i = 0; i < n_; ++i) {
        out[1 + i] += l[r] * dq[r * n_ + i];
        out[1 + n_ + i] += l[r] * dv[r * n_ + i];
      }
    }
  }

  void knot_hessian(const Number* x, const Number* lambda, Number* values) {
    std::vector<double> J(static_cast<std::size_t>(knot_rows_ * n_)), Jm(J.size());
    std::vector<double> H(static_cast<std::size_t>(n_ * n_));
    Index e = 0;
    for (int k = 1; k <= N_; ++k) {
      const Number* l = lambda + knot_row0() + (k - 1) * knot_rows_;
      JointVector q = Eigen::Map<const Eigen::VectorXd>(x + iq(k, 0), n_);
      for (int j = 0; j < n_; ++j) {
        const double step = 1e-6 * std::max(1.0, std::abs(q[j]));
        JointVector qp = q, qm = q;
        qp[j] += step;
        qm[j] -= step;
        problem_->knot->jacobian(qp.data(), J.data());
        problem_->knot->jacobian(qm.data(), Jm.data());
        for (int i = 0; i < n_; ++i) {
          double sum = 0.0;
          for (int r = 0; r < knot_rows_; ++r) {
            const std::size_t at = static_cast<std::size_t>(r * n_ + i);
            sum += l[r] * (J[at] - Jm[at]);
          }
          H[static_cast<std::size_t>(i * n_ + j)] = sum / (2.0 * step);
        }
      }
      for (int a = 0; a < n_; ++a) {
        for (int b = 0; b <= a; ++b) {
          values[e++] = 0.5 * (H[static_cast<std::size_t>(a * n_ + b)] + H[static_cast<std::size_t>(b * n_ + a)]);
        }
      }
    }
  }

  void hessian_values(const Number* x, double obj_factor, const Number* lambda,
                      Number* values) {
    if (terminal_rows_ > 0) terminal_hessian(x, lambda, values);
    values += terminal_hessian_nonzeros();
    if (knot_rows_ > 0) knot_hessian(x, lambda, values);
    values += knot_hessian_nonzeros();
    const double w = problem_->smoothing_weight * obj_factor;
    Index e = 0;
    for (int k = 0; k < N_; ++k) {
      const double h = x[ih(k)];
      const Index r = 3 * n_ * k;
      const Index hh = e++;
      values[hh] = 0.0;
      for (int i = 0; i < n_; ++i) {
        const double a = x[ia(k, i)];
        const double l_vel = lambda[r + i], l_pos = lambda[r + n_ + i],
                     l_bez = lambda[r + 2 * n_ + i];
        values[hh] += -l_pos * a;
        values[e++] = -l_pos + 0.5 * l_bez;
        values[e++] = -l_vel - l_pos * h + 2.0 * w * a;
        values[e++] = 2.0 * w * h;
      }
    }
  }

  const bool exact_hessian_;
  const int n_;
  const int N_;
  const int terminal_rows_;
  const int knot_rows_;
  const bool fix_final_q_;
  const bool fix_final_v_;
  const TranscriptionProblem* problem_ = nullptr;
  TranscriptionSolution* out_ = nullptr;
  std::vector<double> scratch_;
};

// Which rows of a joint the condensed formulation carries (bits of a per-joint mask).
constexpr char kPositionRows = 1;
constexpr char kVelocityRows = 2;

// A joint whose mean speed over the warm start's T, start speed and end speed are all below this
// fraction of its limit starts without knot velocity rows: Ipopt's solution then has no reason
// to make it faster than about twice that, and add_rows_for_violations() catches the rest.
// Measured on motion-bench (1000 cases): at 0.5, rest to rest needed no second solve at 16
// segments but one in 10 % of cases at 12; at 0.4, none at 11-24 segments rest to rest, and
// from starts at up to 0.8 of the velocity limit none at 16-24 segments, 1.6 % at 12.
constexpr double kVelocityRowsMeanSpeed = 0.4;

// The condensed formulation (see the header): x = [T, a_{k,s} at 1 + k·n + s], with joints in
// slots s ordered by the rows they carry (shape_of()). Every row has the
// form r = c0 + c1·T + c2/T + c3/T² + T^p Σ_j coef_j a_{j,s} for one slot s and p in {0, 1, 2},
// so one evaluator serves the end rows (p = 0, divided by T or T² to keep them linear in a), the
// knot velocities (p = 1) and the knot and Bézier positions (p = 2).
class CondensedNlp : public Ipopt::TNLP {
 public:
  // shape: the row mask of each variable slot, joints with more rows first (see shape_of()).
  // jerk: piecewise-linear accelerations, variables at the knots (N + 1 per joint) instead of one
  // per segment, and jerk rows on every segment.
  CondensedNlp(int dof, int segments, std::vector<char> shape, bool jerk)
      : n_(dof), N_(segments), K_(jerk ? segments + 1 : segments), jerk_(jerk),
        shape_(std::move(shape)) {}

  bool same_structure(int dof, int segments, const std::vector<char>& shape, bool jerk) const {
    return dof == n_ && segments == N_ && shape == shape_ && jerk == jerk_;
  }

  // Rebuilds the rows' coefficients from the problem: the structure depends on n, N and the
  // shape only, so problems whose joints need rows differently share it (and Ipopt's symbolic
  // state) once their joints are put into slots by mask. Reuses the vectors' storage.
  void attach(const TranscriptionProblem* p, const std::vector<int>* joint_of_slot,
              TranscriptionSolution* out) {
    problem_ = p;
    out_ = out;
    if (p == nullptr) return;
    joint_of_slot_ = *joint_of_slot;
    slot_of_joint_.resize(static_cast<std::size_t>(n_));
    for (int s = 0; s < n_; ++s) {
      slot_of_joint_[static_cast<std::size_t>(joint_of_slot_[static_cast<std::size_t>(s)])] = s;
    }
    rows_.clear();
    coefs_.clear();
    const Eigen::VectorXd& sigma = p->fractions;
    tau_.resize(static_cast<std::size_t>(N_ + 1));
    tau_[0] = 0.0;
    for (std::size_t k = 0; k < static_cast<std::size_t>(N_); ++k) {
      tau_[k + 1] = tau_[k] + sigma[static_cast<Eigen::Index>(k)];
    }
    const MotionLimits& L = *p->limits;
    const double shrink = 1.0 - p->limit_margin;
    const auto add = [&](int slot, int power, double c0, double c1, double c2, double c3,
                         double lo, double hi, int count, auto coef, int start = 0) {
      rows_.push_back({slot, power, start, static_cast<int>(coefs_.size()), count, c0, c1, c2, c3,
                       lo, hi});
      for (int j = 0; j < count; ++j) coefs_.push_back(coef(j));
    };
    if (jerk_) {
      add_jerk_rows(*p, add);
      return;
    }
    for (int slot = 0; slot < n_; ++slot) {
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      // Σ σ_j a_j + (q̇_0 − q̇_f)/T = 0: the end velocity, divided by T.
      add(slot, 0, 0.0, 0.0, p->v0[i] - p->vf[i], 0.0, 0.0, 0.0, N_,
          [&](int j) { return sigma[j]; });
    }
    for (int slot = 0; slot < n_; ++slot) {
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      // Σ σ_j (1 − τ_j − σ_j/2) a_j + q̇_0/T + (q_0 − q_f)/T² = 0: the end position, divided by T².
      add(slot, 0, 0.0, 0.0, p->v0[i], p->q0[i] - p->qf[i], 0.0, 0.0, N_, [&](int j) {
        return sigma[j] * (1.0 - tau_[static_cast<std::size_t>(j)] - 0.5 * sigma[j]);
      });
    }
    for (int slot = 0; slot < n_; ++slot) {
      if (!(shape_[static_cast<std::size_t>(slot)] & kVelocityRows)) continue;
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      const double vmax = L.velocity[i] * shrink;
      for (int k = 1; k < N_; ++k) {
        add(slot, 1, p->v0[i], 0.0, 0.0, 0.0, -vmax, vmax, k, [&](int j) { return sigma[j]; });
      }
    }
    for (int slot = 0; slot < n_; ++slot) {
      if (!(shape_[static_cast<std::size_t>(slot)] & kPositionRows)) continue;
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      const double span = L.upper[i] - L.lower[i];
      const double inset = std::isfinite(span) ? 0.5 * p->limit_margin * span : 0.0;
      const double lo = finite_or_inf(L.lower[i] + inset), hi = finite_or_inf(L.upper[i] - inset);
      for (int k = 0; k < N_; ++k) {
        const double tk = tau_[static_cast<std::size_t>(k)];
        // The Bézier middle point of segment k, q_k + h_k q̇_k / 2 ...
        add(slot, 2, p->q0[i], p->v0[i] * (tk + 0.5 * sigma[k]), 0.0, 0.0, lo, hi, k, [&](int j) {
          return sigma[j] * (tk - tau_[static_cast<std::size_t>(j)] - 0.5 * sigma[j]) +
                 0.5 * sigma[k] * sigma[j];
        });
        // ... and its end knot q_{k+1} (q_N is the fixed target).
        if (k + 1 < N_) {
          const double te = tau_[static_cast<std::size_t>(k + 1)];
          add(slot, 2, p->q0[i], p->v0[i] * te, 0.0, 0.0, lo, hi, k + 1, [&](int j) {
            return sigma[j] * (te - tau_[static_cast<std::size_t>(j)] - 0.5 * sigma[j]);
          });
        }
      }
    }
  }

  // The rows with piecewise-linear accelerations α_m at the knots (m = 0..N), per segment j of
  // fraction σ_j: Δq̇ = h(α_j + α_{j+1})/2 and Δq = h q̇_j + h²(α_j/3 + α_{j+1}/6), so
  //   q̇_k = q̇_0 + T V_k(α),  V_k = Σ_{j<k} σ_j (α_j + α_{j+1})/2,
  //   q_k = q_0 + q̇_0 T τ_k + T² Q_k(α),
  //   Q_k = Σ_{j<k} σ_j² (α_j/3 + α_{j+1}/6) + σ_j (τ_k − τ_{j+1}) (α_j + α_{j+1})/2.
  // The velocity is quadratic in a segment (Bézier points q̇_k, q̇_k + h α_k/2, q̇_{k+1}) and the
  // position cubic (q_k, q_k + h q̇_k/3, q_k + 2h q̇_k/3 + h² α_k/6, q_{k+1}): bounding the
  // control points bounds every t. The jerk (α_{k+1} − α_k)/(σ_k T) is one row per segment.
  template <typename Add>
  void add_jerk_rows(const TranscriptionProblem& p, const Add& add) {
    const Eigen::VectorXd& sigma = p.fractions;
    const MotionLimits& L = *p.limits;
    const double shrink = 1.0 - p.limit_margin;
    const auto t = [&](int k) { return tau_[static_cast<std::size_t>(k)]; };
    V_.assign(static_cast<std::size_t>(K_), 0.0);
    Q_.assign(static_cast<std::size_t>(K_), 0.0);
    // V and Q coefficients at knot k into V_ and Q_ (entries 0..k).
    const auto at_knot = [&](int k) {
      std::fill(V_.begin(), V_.end(), 0.0);
      std::fill(Q_.begin(), Q_.end(), 0.0);
      for (int j = 0; j < k; ++j) {
        const double sj = sigma[j], rest = t(k) - t(j + 1);
        V_[static_cast<std::size_t>(j)] += 0.5 * sj;
        V_[static_cast<std::size_t>(j + 1)] += 0.5 * sj;
        Q_[static_cast<std::size_t>(j)] += sj * sj / 3.0 + 0.5 * sj * rest;
        Q_[static_cast<std::size_t>(j + 1)] += sj * sj / 6.0 + 0.5 * sj * rest;
      }
    };
    const auto from = [](const std::vector<double>& c) {
      return [&c](int m) { return c[static_cast<std::size_t>(m)]; };
    };
    for (int slot = 0; slot < n_; ++slot) {
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      at_knot(N_);
      // End velocity and position, divided by T and T² as in the constant-acceleration rows.
      add(slot, 0, 0.0, 0.0, p.v0[i] - p.vf[i], 0.0, 0.0, 0.0, K_, from(V_));
      add(slot, 0, 0.0, 0.0, p.v0[i], p.q0[i] - p.qf[i], 0.0, 0.0, K_, from(Q_));
      const double jmax = L.jerk[i] * shrink;
      for (int k = 0; k < N_; ++k) {
        const double inv = 1.0 / sigma[k];
        add(slot, -1, 0.0, 0.0, 0.0, 0.0, -jmax, jmax, 2,
            [inv](int m) { return m == 0 ? -inv : inv; }, k);
      }
    }
    for (int slot = 0; slot < n_; ++slot) {
      if (!(shape_[static_cast<std::size_t>(slot)] & kVelocityRows)) continue;
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      const double vmax = L.velocity[i] * shrink;
      for (int k = 0; k < N_; ++k) {
        at_knot(k);
        if (k > 0) add(slot, 1, p.v0[i], 0.0, 0.0, 0.0, -vmax, vmax, k + 1, from(V_));
        V_[static_cast<std::size_t>(k)] += 0.5 * sigma[k];  // the middle Bézier point
        add(slot, 1, p.v0[i], 0.0, 0.0, 0.0, -vmax, vmax, k + 1, from(V_));
      }
    }
    for (int slot = 0; slot < n_; ++slot) {
      if (!(shape_[static_cast<std::size_t>(slot)] & kPositionRows)) continue;
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      const double span = L.upper[i] - L.lower[i];
      const double inset = std::isfinite(span) ? 0.5 * p.limit_margin * span : 0.0;
      const double lo = finite_or_inf(L.lower[i] + inset), hi = finite_or_inf(L.upper[i] - inset);
      for (int k = 0; k < N_; ++k) {
        at_knot(k);
        const double sk = sigma[k];
        for (int third = 1; third <= 2; ++third) {
          // q_k + (third/3) h q̇_k (+ h² α_k/6 for the second inner point).
          P_.resize(static_cast<std::size_t>(K_));
          for (int m = 0; m < K_; ++m) {
            const std::size_t at = static_cast<std::size_t>(m);
            P_[at] = Q_[at] + third / 3.0 * sk * V_[at];
          }
          if (third == 2) P_[static_cast<std::size_t>(k)] += sk * sk / 6.0;
          add(slot, 2, p.q0[i], p.v0[i] * (t(k) + third / 3.0 * sk), 0.0, 0.0, lo, hi, k + 1,
              from(P_));
        }
        if (k + 1 < N_) {
          at_knot(k + 1);
          add(slot, 2, p.q0[i], p.v0[i] * t(k + 1), 0.0, 0.0, lo, hi, k + 2, from(Q_));
        }
      }
    }
  }

  // Variable of knot (jerk) or segment k's acceleration in slot s.
  Index ia(int k, int s) const { return 1 + k * n_ + s; }
  Index ia_joint(int k, int i) const { return ia(k, slot_of_joint_[static_cast<std::size_t>(i)]); }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 1 + K_ * n_;
    m = static_cast<Index>(rows_.size());
    nnz_jac_g = static_cast<Index>(rows_.size() + coefs_.size());
    nnz_h_lag = 1 + K_ * n_;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l,
                       Number* g_u) override {
    const MotionLimits& L = *problem_->limits;
    const double shrink = 1.0 - problem_->limit_margin;
    x_l[0] = problem_->T_min;
    x_u[0] = problem_->T_max;
    for (int k = 0; k < K_; ++k) {
      for (int i = 0; i < n_; ++i) {
        // With jerk limits the acceleration starts and ends at zero, as the state at rest does.
        const bool end = jerk_ && (k == 0 || k == N_);
        x_l[ia_joint(k, i)] = end ? 0.0 : -L.acceleration[i] * shrink;
        x_u[ia_joint(k, i)] = end ? 0.0 : L.acceleration[i] * shrink;
      }
    }
    for (std::size_t r = 0; r < rows_.size(); ++r) g_l[r] = rows_[r].lo, g_u[r] = rows_[r].hi;
    return true;
  }

  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    const double T = problem_->T_start;
    x[0] = T;
    const auto mean = [&](int k, int i) {
      return (problem_->v_start(i, k + 1) - problem_->v_start(i, k)) / (problem_->fractions[k] * T);
    };
    for (int i = 0; i < n_; ++i) {
      if (!jerk_) {
        for (int k = 0; k < N_; ++k) x[ia_joint(k, i)] = mean(k, i);
        continue;
      }
      // Knot accelerations: the neighbouring segments' mean (zero at the ends).
      for (int k = 0; k <= N_; ++k) {
        x[ia_joint(k, i)] = k == 0 || k == N_ ? 0.0 : 0.5 * (mean(k - 1, i) + mean(k, i));
      }
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = x[0];
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    grad[0] = 1.0;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const double T = x[0];
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const Row& row = rows_[r];
      const double s = weighted_sum(row, x);
      g[r] = row.c0 + row.c1 * T + row.c2 / T + row.c3 / (T * T) + power(T, row.p) * s;
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* irow, Index* jcol,
                  Number* values) override {
    Index e = 0;
    if (values == nullptr) {
      for (std::size_t r = 0; r < rows_.size(); ++r) {
        const Row& row = rows_[r];
        irow[e] = static_cast<Index>(r), jcol[e] = 0, ++e;
        for (int j = 0; j < row.count; ++j) {
          irow[e] = static_cast<Index>(r), jcol[e] = ia(row.start + j, row.slot), ++e;
        }
      }
      return true;
    }
    const double T = x[0];
    for (const Row& row : rows_) {
      const double s = weighted_sum(row, x);
      values[e++] = row.c1 - row.c2 / (T * T) - 2.0 * row.c3 / (T * T * T) +
                    (row.p != 0 ? row.p * power(T, row.p - 1) * s : 0.0);
      const double scale = power(T, row.p);
      for (int j = 0; j < row.count; ++j) values[e++] = scale * coef(row, j);
    }
    return true;
  }

  // Lower triangle: (T, T), then (a_m, T) for every acceleration; the a-a block is zero.
  bool eval_h(Index, const Number* x, bool, Number, Index, const Number* lambda, bool, Index,
              Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      irow[0] = 0, jcol[0] = 0;
      for (int m = 0; m < K_ * n_; ++m) irow[1 + m] = 1 + m, jcol[1 + m] = 0;
      return true;
    }
    const double T = x[0];
    std::fill(values, values + 1 + K_ * n_, 0.0);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const Row& row = rows_[r];
      const double l = lambda[r];
      if (l == 0.0) continue;
      double d2 = 2.0 * row.c2 / (T * T * T) + 6.0 * row.c3 / (T * T * T * T);
      const int curvature = row.p * (row.p - 1);  // d²(T^p)/dT² = p(p − 1) T^(p−2)
      if (curvature != 0) d2 += curvature * power(T, row.p - 2) * weighted_sum(row, x);
      values[0] += l * d2;
      if (row.p == 0) continue;
      const double cross = l * row.p * power(T, row.p - 1);
      for (int j = 0; j < row.count; ++j) {
        values[ia(row.start + j, row.slot)] += cross * coef(row, j);
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_->converged = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    const double T = x[0];
    Eigen::VectorXd knots(N_ + 1);
    for (int k = 0; k <= N_; ++k) knots[k] = T * tau_[static_cast<std::size_t>(k)];
    knots[N_] = T;
    Eigen::MatrixXd a(n_, N_), jerk = Eigen::MatrixXd::Zero(n_, N_);
    for (int k = 0; k < N_; ++k) {
      for (int i = 0; i < n_; ++i) {
        a(i, k) = x[ia_joint(k, i)];
        if (jerk_) jerk(i, k) = (x[ia_joint(k + 1, i)] - a(i, k)) / (knots[k + 1] - knots[k]);
      }
    }
    out_->T = T;
    out_->trajectory = JointTrajectory(std::move(knots), problem_->q0, problem_->v0, std::move(a),
                                       std::move(jerk));
    out_->q_final = out_->trajectory.knot_positions().col(N_);
  }

 private:
  struct Row {
    int slot, p, start, first, count;  // coefs_[first + j] multiplies variable ia(start + j, slot)
    double c0, c1, c2, c3, lo, hi;
  };

  static double power(double T, int p) {
    switch (p) {
      case -3: return 1.0 / (T * T * T);
      case -2: return 1.0 / (T * T);
      case -1: return 1.0 / T;
      case 0: return 1.0;
      case 1: return T;
      default: return T * T;
    }
  }

  double coef(const Row& row, int j) const {
    return coefs_[static_cast<std::size_t>(row.first + j)];
  }

  double weighted_sum(const Row& row, const Number* x) const {
    double s = 0.0;
    for (int j = 0; j < row.count; ++j) s += coef(row, j) * x[ia(row.start + j, row.slot)];
    return s;
  }

  const int n_;
  const int N_;
  const int K_;  // acceleration variables per joint: N, or N + 1 with jerk
  const bool jerk_;
  const std::vector<char> shape_;  // per slot: kPositionRows | kVelocityRows
  std::vector<int> joint_of_slot_, slot_of_joint_;
  const TranscriptionProblem* problem_ = nullptr;
  TranscriptionSolution* out_ = nullptr;
  std::vector<Row> rows_;
  std::vector<double> coefs_;
  std::vector<double> tau_;
  std::vector<double> V_, Q_, P_;  // jerk rows' coefficient scratch
};

// The rows each joint starts with: velocity rows unless its mean, start and end speeds are all
// well below its limit; position rows for none (see the header).
std::vector<char> initial_rows(const TranscriptionProblem& p) {
  const MotionLimits& L = *p.limits;
  std::vector<char> rows(static_cast<std::size_t>(L.dof()), 0);
  for (int i = 0; i < L.dof(); ++i) {
    const double mean_speed = std::abs(p.qf[i] - p.q0[i]) / p.T_start;
    const double speed = std::max({mean_speed, std::abs(p.v0[i]), std::abs(p.vf[i])});
    if (speed >= kVelocityRowsMeanSpeed * L.velocity[i]) {
      rows[static_cast<std::size_t>(i)] |= kVelocityRows;
    }
  }
  return rows;
}

// Adds the rows of every joint whose trajectory leaves a limit it had no rows for: velocity at the
// knots (it is linear in between), position at the exact extremes of every segment. True when it
// added any.
bool add_rows_for_violations(const MotionLimits& L, const JointTrajectory& t,
                             std::vector<char>* rows) {
  bool added = false;
  for (int i = 0; i < t.dof(); ++i) {
    char& mask = (*rows)[static_cast<std::size_t>(i)];
    if (!(mask & kVelocityRows)) {
      // At the knots, and inside the segments where a jerk makes the velocity quadratic.
      double v_max = 0.0;
      for (int k = 0; k < t.segments(); ++k) {
        double lo = 0.0, hi = 0.0, v_abs = 0.0;
        t.extremes(i, k, &lo, &hi, &v_abs);
        v_max = std::max(v_max, v_abs);
      }
      if (v_max > L.velocity[i]) {
        mask |= kVelocityRows;
        added = true;
      }
    }
    if (mask & kPositionRows) continue;
    for (int k = 0; k < t.segments(); ++k) {
      double lo = 0.0, hi = 0.0, v_abs = 0.0;
      t.extremes(i, k, &lo, &hi, &v_abs);
      if (lo < L.lower[i] || hi > L.upper[i]) {
        mask |= kPositionRows;
        added = true;
        break;
      }
    }
  }
  return added;
}

// Slots for the joints, those with more rows first (stable), and the mask of each slot.
void shape_of(const std::vector<char>& row_mask, std::vector<int>* joint_of_slot,
              std::vector<char>* shape) {
  joint_of_slot->resize(row_mask.size());
  for (std::size_t i = 0; i < row_mask.size(); ++i) (*joint_of_slot)[i] = static_cast<int>(i);
  std::stable_sort(joint_of_slot->begin(), joint_of_slot->end(), [&](int a, int b) {
    return row_mask[static_cast<std::size_t>(a)] > row_mask[static_cast<std::size_t>(b)];
  });
  shape->resize(row_mask.size());
  for (std::size_t s = 0; s < row_mask.size(); ++s) {
    (*shape)[s] = row_mask[static_cast<std::size_t>((*joint_of_slot)[s])];
  }
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_application(
    const TranscriptionSolver::Settings& settings, bool condensed);

// Condensed problems of different shapes alternate from solve to solve (which joints need rows
// depends on the move): one application per recent shape keeps each one's structures for
// ReOptimizeTNLP instead of rebuilding Ipopt and MUMPS on every change.
constexpr std::size_t kCondensedShapes = 6;

struct CondensedEntry {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<CondensedNlp> nlp;
  bool solved = false;       // nlp has been optimised by app (ReOptimizeTNLP allowed)
  std::uint64_t used = 0;    // for least-recently-used replacement
};

}  // namespace

struct TranscriptionSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  // The last problem's NLP of each formulation, reused when the shape repeats; ReOptimizeTNLP
  // only accepts the TNLP that the application optimised last.
  Ipopt::SmartPtr<TranscriptionNlp> nlp;
  std::vector<CondensedEntry> condensed;
  std::uint64_t clock = 0;
  Settings settings;

  CondensedEntry& condensed_entry(int dof, int segments, const std::vector<char>& shape,
                                  bool jerk) {
    ++clock;
    for (CondensedEntry& e : condensed) {
      if (e.nlp->same_structure(dof, segments, shape, jerk)) {
        e.used = clock;
        return e;
      }
    }
    if (condensed.size() < kCondensedShapes) {
      condensed.push_back({make_application(settings, true), nullptr, false, 0});
    }
    CondensedEntry& e = *std::min_element(
        condensed.begin(), condensed.end(),
        [](const CondensedEntry& a, const CondensedEntry& b) { return a.used < b.used; });
    e.nlp = new CondensedNlp(dof, segments, shape, jerk);
    e.solved = false;
    e.used = clock;
    return e;
  }

  static Ipopt::ApplicationReturnStatus run(Ipopt::IpoptApplication& app,
                                            const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, bool reuse,
                                            TranscriptionSolution* solution) {
    Ipopt::ApplicationReturnStatus status;
    {
      const std::lock_guard<std::mutex> lock(ipopt_mutex());
      status = reuse ? app.ReOptimizeTNLP(tnlp) : app.OptimizeTNLP(tnlp);
    }
    solution->ipopt_status = static_cast<int>(status);
    ++solution->solves;
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app.Statistics();
    if (Ipopt::IsValid(stats)) solution->iterations += stats->IterationCount();
    return status;
  }
};

namespace {

Ipopt::SmartPtr<Ipopt::IpoptApplication> make_application(
    const TranscriptionSolver::Settings& settings, bool condensed) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetNumericValue("tol", settings.tolerance);
  // The trajectory is rebuilt from the accelerations, so the dynamics residual becomes the final
  // state's error: hold it tighter than the optimality tolerance.
  o.SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
  o.SetIntegerValue("max_iter", settings.max_iterations);
  // Simple bounds are the joint limits: never relax them, even by round-off.
  o.SetNumericValue("bound_relax_factor", 0.0);
  // A warm start near the optimum: a small fixed barrier schedule beats the adaptive one, whose
  // quality-function search costs more than the iterations it saves on problems this size.
  o.SetStringValue("mu_strategy", "monotone");
  o.SetNumericValue("mu_init", 1e-3);
  // Iterative refinement only when the residual test asks for it: one back-solve fewer per
  // iteration (about 15 % of a warm-started solve here).
  o.SetIntegerValue("min_refinement_steps", 0);
  // MUMPS' default 1000 % workspace over-allocation is page-fault time on every factorisation.
  o.SetIntegerValue("mumps_mem_percent", 5);
  o.SetStringValue("hessian_approximation", settings.exact_hessian ? "exact" : "limited-memory");
  if (condensed) {
    // Each MUMPS call costs a fixed ~0.05 ms beyond its arithmetic here (MUMPS 5.5 sizes its whole
    // save/restore structure on every call), so calls are what a solve spends: start the equality
    // multipliers at zero instead of a least-squares solve of their own. The condensed system is
    // small and well scaled (rad, s): AMD ordering and no MUMPS scaling save the analysis and the
    // per-factorisation scaling pass (about 15 % of the instructions of a solve, measured with
    // callgrind; iterations and T unchanged over the benchmark's cases).
    o.SetNumericValue("constr_mult_init_max", 0.0);
    o.SetIntegerValue("mumps_pivot_order", 0);
    o.SetIntegerValue("mumps_scaling", 0);
  }
  app->Initialize();
  return app;
}

}  // namespace

TranscriptionSolver::TranscriptionSolver(const Settings& settings) : impl_(new Impl) {
  impl_->settings = settings;
  impl_->app = make_application(settings, false);
}

TranscriptionSolver::~TranscriptionSolver() = default;

bool TranscriptionSolver::condensable(const TranscriptionProblem& p) {
  return p.condense && p.fix_final_q && p.fix_final_v && p.terminal == nullptr &&
         p.knot == nullptr && p.smoothing_weight == 0.0;
}

TranscriptionSolution TranscriptionSolver::solve(const TranscriptionProblem& problem) {
  TranscriptionSolution solution;
  if (problem.jerk_limited &&
      (!condensable(problem) || problem.limits->jerk.size() != problem.limits->dof())) {
    throw std::invalid_argument(
        "jerk-limited transcription needs the condensed formulation and one jerk limit per joint");
  }
  if (condensable(problem)) {
    solution.condensed = true;
    // Rows only where a limit can bind (see initial_rows()); a joint whose solution leaves a
    // limit without rows gets them and the problem solves again, at most twice per joint.
    std::vector<char> row_mask = initial_rows(problem);
    std::vector<int> joint_of_slot;
    std::vector<char> shape;
    const int dof = problem.limits->dof();
    const int segments = static_cast<int>(problem.fractions.size());
    for (;;) {
      shape_of(row_mask, &joint_of_slot, &shape);
      CondensedEntry& entry = impl_->condensed_entry(dof, segments, shape, problem.jerk_limited);
      TranscriptionSolution attempt;
      attempt.condensed = true;
      attempt.solves = solution.solves;
      attempt.iterations = solution.iterations;
      entry.nlp->attach(&problem, &joint_of_slot, &attempt);
      Impl::run(*entry.app, Ipopt::GetRawPtr(entry.nlp), entry.solved, &attempt);
      entry.nlp->attach(nullptr, nullptr, nullptr);
      entry.solved = true;
      attempt.position_rows_joints = static_cast<int>(std::count_if(
          row_mask.begin(), row_mask.end(), [](char m) { return (m & kPositionRows) != 0; }));
      solution = std::move(attempt);
      if (!solution.converged || solution.trajectory.segments() == 0 ||
          !add_rows_for_violations(*problem.limits, solution.trajectory, &row_mask)) {
        return solution;
      }
    }
  }
  const bool reuse = Ipopt::IsValid(impl_->nlp) && impl_->nlp->same_structure(problem);
  if (!reuse) impl_->nlp = new TranscriptionNlp(problem, impl_->settings.exact_hessian);
  impl_->nlp->attach(&problem, &solution);
  Impl::run(*impl_->app, Ipopt::GetRawPtr(impl_->nlp), reuse, &solution);
  impl_->nlp->attach(nullptr, nullptr);
  return solution;
}

Eigen::VectorXd uniform_fractions(int segments) {
  return Eigen::VectorXd::Constant(segments, 1.0 / segments);
}

Eigen::VectorXd profile_fractions(const SynchronizedProfile& profile, int segments) {
  const double T = profile.duration();
  if (!(T > 0.0)) return uniform_fractions(segments);
  const Eigen::VectorXd switches = JointTrajectory::FromProfile(profile).knots() / T;
  const Eigen::Index intervals = switches.size() - 1;
  // Split the interval with the longest pieces until the count is reached (ties: the earliest).
  std::vector<int> pieces(static_cast<std::size_t>(intervals), 1);
  for (Eigen::Index extra = intervals; extra < segments; ++extra) {
    Eigen::Index best = 0;
    double longest = -1.0;
    for (Eigen::Index j = 0; j < intervals; ++j) {
      const double piece = (switches[j + 1] - switches[j]) / pieces[static_cast<std::size_t>(j)];
      if (piece > longest) longest = piece, best = j;
    }
    ++pieces[static_cast<std::size_t>(best)];
  }
  std::vector<double> fractions;
  for (Eigen::Index j = 0; j < intervals; ++j) {
    const int count = pieces[static_cast<std::size_t>(j)];
    for (int c = 0; c < count; ++c) fractions.push_back((switches[j + 1] - switches[j]) / count);
  }
  return Eigen::Map<Eigen::VectorXd>(fractions.data(), static_cast<Eigen::Index>(fractions.size()));
}

void warm_start(const SynchronizedProfile& profile, TranscriptionProblem* problem) {
  const int n = profile.dof();
  const Eigen::Index N = problem->fractions.size();
  problem->T_start = std::max(profile.duration(), problem->T_min);
  problem->q_start.resize(n, N + 1);
  problem->v_start.resize(n, N + 1);
  double t = 0.0;
  for (Eigen::Index k = 0; k <= N; ++k) {
    profile.sample(t, problem->q_start.col(k).data(), problem->v_start.col(k).data(), nullptr);
    if (k < N) t += problem->fractions[k] * problem->T_start;
  }
}

}  // namespace dockplan::solver::internal
