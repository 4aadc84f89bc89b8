#pragma once
// Private to solver/: the condensed formulation of the joint transcription (joint_transcription.hpp)
// as an Ipopt TNLP: only T and the accelerations are variables, with limit rows only for the
// joints that need them (initial_rows(), add_rows_for_violations()).

#include <cstddef>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <IpTNLP.hpp>

#include "motion/joint_transcription.hpp"
#include "motion/transcription_nlp_bounds.hpp"

namespace dockplan::solver::internal {

// Which rows of a joint the condensed formulation carries (bits of a per-joint mask).
inline constexpr char kPositionRows = 1;
inline constexpr char kVelocityRows = 2;

// A joint whose mean speed over the warm start's T, start speed and end speed are all below this
// fraction of its limit starts without knot velocity rows: Ipopt's solution then has no reason
// to make it faster than about twice that, and add_rows_for_violations() catches the rest.
// Measured on motion-bench (1000 cases): at 0.5, rest to rest needed no second solve at 16
// segments but one in 10 % of cases at 12; at 0.4, none at 11-24 segments rest to rest, and
// from starts at up to 0.8 of the velocity limit none at 16-24 segments, 1.6 % at 12.
inline constexpr double kVelocityRowsMeanSpeed = 0.4;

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
      const double vmax = L.velocity()[i] * shrink;
      for (int k = 1; k < N_; ++k) {
        add(slot, 1, p->v0[i], 0.0, 0.0, 0.0, -vmax, vmax, k, [&](int j) { return sigma[j]; });
      }
    }
    for (int slot = 0; slot < n_; ++slot) {
      if (!(shape_[static_cast<std::size_t>(slot)] & kPositionRows)) continue;
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      const double span = L.upper()[i] - L.lower()[i];
      const double inset = std::isfinite(span) ? 0.5 * p->limit_margin * span : 0.0;
      const double lo = finite_or_inf(L.lower()[i] + inset), hi = finite_or_inf(L.upper()[i] - inset);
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
      const double jmax = L.jerk()[i] * shrink;
      for (int k = 0; k < N_; ++k) {
        const double inv = 1.0 / sigma[k];
        add(slot, -1, 0.0, 0.0, 0.0, 0.0, -jmax, jmax, 2,
            [inv](int m) { return m == 0 ? -inv : inv; }, k);
      }
    }
    for (int slot = 0; slot < n_; ++slot) {
      if (!(shape_[static_cast<std::size_t>(slot)] & kVelocityRows)) continue;
      const int i = joint_of_slot_[static_cast<std::size_t>(slot)];
      const double vmax = L.velocity()[i] * shrink;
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
      const double span = L.upper()[i] - L.lower()[i];
      const double inset = std::isfinite(span) ? 0.5 * p.limit_margin * span : 0.0;
      const double lo = finite_or_inf(L.lower()[i] + inset), hi = finite_or_inf(L.upper()[i] - inset);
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
        x_l[ia_joint(k, i)] = end ? 0.0 : -L.acceleration()[i] * shrink;
        x_u[ia_joint(k, i)] = end ? 0.0 : L.acceleration()[i] * shrink;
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
inline std::vector<char> initial_rows(const TranscriptionProblem& p) {
  const MotionLimits& L = *p.limits;
  std::vector<char> rows(static_cast<std::size_t>(L.dof()), 0);
  for (int i = 0; i < L.dof(); ++i) {
    const double mean_speed = std::abs(p.qf[i] - p.q0[i]) / p.T_start;
    const double speed = std::max({mean_speed, std::abs(p.v0[i]), std::abs(p.vf[i])});
    if (speed >= kVelocityRowsMeanSpeed * L.velocity()[i]) {
      rows[static_cast<std::size_t>(i)] |= kVelocityRows;
    }
  }
  return rows;
}

// Adds the rows of every joint whose trajectory leaves a limit it had no rows for: velocity at the
// knots (it is linear in between), position at the exact extremes of every segment. True when it
// added any.
inline bool add_rows_for_violations(const MotionLimits& L, const JointTrajectory& t,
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
      if (v_max > L.velocity()[i]) {
        mask |= kVelocityRows;
        added = true;
      }
    }
    if (mask & kPositionRows) continue;
    for (int k = 0; k < t.segments(); ++k) {
      double lo = 0.0, hi = 0.0, v_abs = 0.0;
      t.extremes(i, k, &lo, &hi, &v_abs);
      if (lo < L.lower()[i] || hi > L.upper()[i]) {
        mask |= kPositionRows;
        added = true;
        break;
      }
    }
  }
  return added;
}

// Slots for the joints, those with more rows first (stable), and the mask of each slot.
inline void shape_of(const std::vector<char>& row_mask, std::vector<int>* joint_of_slot,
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

}  // namespace dockplan::solver::internal
