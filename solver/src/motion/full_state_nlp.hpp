#pragma once
// Private to solver/: the full-state formulation of the joint transcription (joint_transcription.hpp)
// as an Ipopt TNLP: knot states, accelerations and segment durations are all variables. Used for
// interception (terminal rows), preparation (knot rows) and whenever the condensed form does not
// apply.

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <IpTNLP.hpp>

#include "motion/joint_transcription.hpp"
#include "motion/transcription_nlp_bounds.hpp"

namespace dockplan::solver::internal {

// Variable layout: x = [T, (q_k, v_k) for k = 0..N, a_k for k = 0..N-1, h_k for k = 0..N-1].
// Each segment has its own duration h_k, tied to its neighbour by σ_{k+1} h_k = σ_k h_{k+1} and
// to T by σ_{N-1} T = h_{N-1}: every row then touches one segment only, the KKT matrix stays
// banded, and the sparse factorisation costs O(N) instead of filling in along a dense T column.
// Rows per segment k and joint i: velocity dynamics, position dynamics, Bézier middle point; then
// the N - 1 chain rows and the T row, then the terminal rows, then the knot rows of knots 1..N.
class FullStateNlp : public Ipopt::TNLP {
 public:
  FullStateNlp(const TranscriptionProblem& p, bool exact_hessian)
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
      const double span = L.upper()[i] - L.lower()[i];
      const double inset = std::isfinite(span) ? 0.5 * problem_->limit_margin * span : 0.0;
      const double lo = finite_or_inf(L.lower()[i] + inset), hi = finite_or_inf(L.upper()[i] - inset);
      for (int k = 0; k <= N_; ++k) {
        x_l[iq(k, i)] = lo;
        x_u[iq(k, i)] = hi;
        x_l[iv(k, i)] = -L.velocity()[i] * shrink;
        x_u[iv(k, i)] = L.velocity()[i] * shrink;
      }
      for (int k = 0; k < N_; ++k) {
        x_l[ia(k, i)] = -L.acceleration()[i] * shrink;
        x_u[ia(k, i)] = L.acceleration()[i] * shrink;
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

}  // namespace dockplan::solver::internal
