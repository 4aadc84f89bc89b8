#include "dockplan/solver/motion/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "dockplan/solver/motion/synchronized_profile.hpp"

namespace dockplan::solver {
namespace {

// Segments shorter than this (s) are round-off between coinciding phase switches.
constexpr double kMinSegment = 1e-12;
constexpr double kRelativeTolerance = 1e-9;

struct Extremes {
  double q_min, q_max, v_abs;
};

// Exact extremes of one joint over one segment: q(τ) = q + vτ + aτ²/2 + jτ³/6 on [0, h], so v is
// at most quadratic (extreme where a + jτ = 0) and q cubic (extremes where v(τ) = 0).
Extremes segment_extremes(double q, double v, double a, double j, double h) {
  const auto q_at = [&](double t) { return q + t * (v + t * (0.5 * a + t * j / 6.0)); };
  const auto v_at = [&](double t) { return v + t * (a + 0.5 * j * t); };
  const double q_end = q_at(h);
  Extremes e{std::min(q, q_end), std::max(q, q_end), std::max(std::abs(v), std::abs(v_at(h)))};
  if (j != 0.0) {
    const double t_peak = -a / j;
    if (t_peak > 0.0 && t_peak < h) e.v_abs = std::max(e.v_abs, std::abs(v_at(t_peak)));
  }
  // Roots of v(τ) = v + aτ + jτ²/2 inside the segment.
  double roots[2];
  int count = 0;
  if (j == 0.0) {
    if (a != 0.0) roots[count++] = -v / a;
  } else {
    const double disc = a * a - 2.0 * j * v;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      roots[count++] = (-a - s) / j;
      roots[count++] = (-a + s) / j;
    }
  }
  for (int r = 0; r < count; ++r) {
    if (!(roots[r] > 0.0 && roots[r] < h)) continue;
    const double q_turn = q_at(roots[r]);
    e.q_min = std::min(e.q_min, q_turn);
    e.q_max = std::max(e.q_max, q_turn);
  }
  return e;
}

void note(LimitCheck* check, const MotionLimits& limits, int i, double t, const char* what,
          double value) {
  check->ok = false;
  if (!check->violation.empty()) return;
  std::string buffer = fmt::format("joint {} at t = {:.6f} s: {} {:.9g}", limits.names()[i].c_str(),
                t, what, value);
  check->violation = buffer;
}

void check_value(LimitCheck* check, const MotionLimits& limits, int i, double t, double q,
                 double v, double a) {
  const double v_ratio = std::abs(v) / limits.velocity()[i];
  const double a_ratio = std::abs(a) / limits.acceleration()[i];
  const double margin = std::min(q - limits.lower()[i], limits.upper()[i] - q);
  check->velocity_ratio = std::max(check->velocity_ratio, v_ratio);
  check->acceleration_ratio = std::max(check->acceleration_ratio, a_ratio);
  check->position_margin = std::min(check->position_margin, margin);
  const double span = std::isfinite(limits.upper()[i] - limits.lower()[i])
                          ? limits.upper()[i] - limits.lower()[i]
                          : 1.0;
  if (v_ratio > 1.0 + kRelativeTolerance) note(check, limits, i, t, "velocity", v);
  if (a_ratio > 1.0 + kRelativeTolerance) note(check, limits, i, t, "acceleration", a);
  if (margin < -kRelativeTolerance * span) note(check, limits, i, t, "position", q);
}

}  // namespace

JointTrajectory::JointTrajectory(Eigen::VectorXd knots, const JointVector& q0,
                                 const JointVector& v0, Eigen::MatrixXd accelerations)
    : JointTrajectory(std::move(knots), q0, v0, accelerations,
                      Eigen::MatrixXd::Zero(accelerations.rows(), accelerations.cols())) {}

JointTrajectory::JointTrajectory(Eigen::VectorXd knots, const JointVector& q0,
                                 const JointVector& v0, Eigen::MatrixXd accelerations,
                                 Eigen::MatrixXd jerks)
    : knots_(std::move(knots)), a_(std::move(accelerations)), j_(std::move(jerks)) {
  const Eigen::Index n = q0.size();
  const Eigen::Index N = a_.cols();
  if (v0.size() != n || a_.rows() != n || knots_.size() != N + 1 || j_.rows() != n ||
      j_.cols() != N) {
    throw std::invalid_argument(
        "JointTrajectory: sizes of knots, q0, v0, accelerations and jerks differ");
  }
  if (knots_[0] != 0.0) throw std::invalid_argument("JointTrajectory: first knot must be 0");
  q_.resize(n, N + 1);
  v_.resize(n, N + 1);
  q_.col(0) = q0;
  v_.col(0) = v0;
  for (Eigen::Index k = 0; k < N; ++k) {
    const double h = knots_[k + 1] - knots_[k];
    if (!(h > 0.0)) throw std::invalid_argument("JointTrajectory: knots must increase");
    q_.col(k + 1) = q_.col(k) + h * v_.col(k) + 0.5 * h * h * a_.col(k) + h * h * h / 6.0 * j_.col(k);
    v_.col(k + 1) = v_.col(k) + h * a_.col(k) + 0.5 * h * h * j_.col(k);
  }
}

JointTrajectory JointTrajectory::FromProfile(const SynchronizedProfile& profile) {
  const int n = profile.dof();
  std::vector<double> times{0.0, profile.duration()};
  for (int i = 0; i < n; ++i) {
    const JointProfile& p = profile.joint(i);
    times.push_back(p.t1);
    times.push_back(p.t1 + p.t2);
  }
  std::sort(times.begin(), times.end());
  std::vector<double> knots{0.0};
  for (double t : times) {
    if (t > knots.back() + kMinSegment && t <= profile.duration()) knots.push_back(t);
  }
  const Eigen::Index N = static_cast<Eigen::Index>(knots.size()) - 1;
  Eigen::MatrixXd a(n, N);
  JointVector q0(n), v0(n), scratch(n);
  profile.sample(0.0, q0.data(), v0.data(), nullptr);
  for (Eigen::Index k = 0; k < N; ++k) {
    const double mid = 0.5 * (knots[static_cast<std::size_t>(k)] + knots[static_cast<std::size_t>(k + 1)]);
    profile.sample(mid, nullptr, nullptr, scratch.data());
    a.col(k) = scratch;
  }
  return JointTrajectory(Eigen::Map<Eigen::VectorXd>(knots.data(), N + 1), q0, v0, std::move(a));
}

void JointTrajectory::sample(double t, double* q, double* v, double* a) const {
  const int n = dof();
  if (segments() == 0 || t >= duration()) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Index last = q_.cols() - 1;
      if (q != nullptr) q[i] = q_(i, last);
      if (v != nullptr) v[i] = segments() == 0 ? 0.0 : v_(i, last);
      if (a != nullptr) a[i] = 0.0;
    }
    return;
  }
  t = std::max(t, 0.0);
  const auto* begin = knots_.data();
  const auto* end = begin + knots_.size();
  const Eigen::Index k = std::clamp<Eigen::Index>(std::upper_bound(begin, end, t) - begin - 1, 0,
                                                  segments() - 1);
  const double dt = t - knots_[k];
  for (int i = 0; i < n; ++i) {
    const double acc = a_(i, k), jerk = j_(i, k);
    if (q != nullptr) q[i] = q_(i, k) + dt * (v_(i, k) + dt * (0.5 * acc + dt * jerk / 6.0));
    if (v != nullptr) v[i] = v_(i, k) + dt * (acc + 0.5 * jerk * dt);
    if (a != nullptr) a[i] = acc + jerk * dt;
  }
}

void JointTrajectory::extremes(int i, int k, double* q_min, double* q_max, double* v_abs) const {
  const Extremes e = segment_extremes(q_(i, k), v_(i, k), a_(i, k), j_(i, k),
                                      knots_[k + 1] - knots_[k]);
  *q_min = e.q_min;
  *q_max = e.q_max;
  *v_abs = e.v_abs;
}

LimitCheck check_limits(const MotionLimits& limits, const JointTrajectory& trajectory,
                        int samples_per_segment) {
  LimitCheck check;
  check.position_margin = std::numeric_limits<double>::infinity();
  const int n = trajectory.dof();
  JointVector q(n), v(n), a(n);
  const Eigen::VectorXd& knots = trajectory.knots();
  for (int k = 0; k < trajectory.segments(); ++k) {
    const double h = knots[k + 1] - knots[k];
    for (int s = 0; s < samples_per_segment; ++s) {
      const double t = knots[k] + h * (s + 0.5) / samples_per_segment;
      trajectory.sample(t, q.data(), v.data(), a.data());
      for (int i = 0; i < n; ++i) check_value(&check, limits, i, t, q[i], v[i], a[i]);
    }
    for (int i = 0; i < n; ++i) {
      const double acc = trajectory.accelerations()(i, k), jerk = trajectory.jerks()(i, k);
      const Extremes e = segment_extremes(trajectory.knot_positions()(i, k),
                                          trajectory.knot_velocities()(i, k), acc, jerk, h);
      // The acceleration is linear in a segment: its extremes are the segment's ends.
      const double acc_end = acc + jerk * h;
      const double acc_abs = std::max(std::abs(acc), std::abs(acc_end));
      check_value(&check, limits, i, knots[k], e.q_min, e.v_abs, acc_abs);
      check_value(&check, limits, i, knots[k], e.q_max, e.v_abs, acc_abs);
      if (limits.jerk().size() == static_cast<Eigen::Index>(n)) {
        const double ratio = std::abs(jerk) / limits.jerk()[i];
        check.jerk_ratio = std::max(check.jerk_ratio, ratio);
        if (ratio > 1.0 + kRelativeTolerance) note(&check, limits, i, knots[k], "jerk", jerk);
      }
    }
  }
  return check;
}

}  // namespace dockplan::solver
