#include "dockplan/solver/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dockplan/solver/synchronized_profile.hpp"

namespace dockplan::solver {
namespace {

// Segments shorter than this (s) are round-off between coinciding phase switches.
constexpr double kMinSegment = 1e-12;
constexpr double kRelativeTolerance = 1e-9;

struct Extremes {
  double q_min, q_max, v_abs;
};

// Exact extremes of one joint over one segment: q is quadratic, v linear.
Extremes segment_extremes(double q, double v, double a, double h) {
  const double q_end = q + v * h + 0.5 * a * h * h;
  const double v_end = v + a * h;
  Extremes e{std::min(q, q_end), std::max(q, q_end), std::max(std::abs(v), std::abs(v_end))};
  if (a != 0.0) {
    const double t_turn = -v / a;
    if (t_turn > 0.0 && t_turn < h) {
      const double q_turn = q + 0.5 * v * t_turn;
      e.q_min = std::min(e.q_min, q_turn);
      e.q_max = std::max(e.q_max, q_turn);
    }
  }
  return e;
}

void note(LimitCheck* check, const MotionLimits& limits, int i, double t, const char* what,
          double value) {
  check->ok = false;
  if (!check->violation.empty()) return;
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "joint %s at t = %.6f s: %s %.9g", limits.names[i].c_str(),
                t, what, value);
  check->violation = buffer;
}

void check_value(LimitCheck* check, const MotionLimits& limits, int i, double t, double q,
                 double v, double a) {
  const double v_ratio = std::abs(v) / limits.velocity[i];
  const double a_ratio = std::abs(a) / limits.acceleration[i];
  const double margin = std::min(q - limits.lower[i], limits.upper[i] - q);
  check->velocity_ratio = std::max(check->velocity_ratio, v_ratio);
  check->acceleration_ratio = std::max(check->acceleration_ratio, a_ratio);
  check->position_margin = std::min(check->position_margin, margin);
  const double span = std::isfinite(limits.upper[i] - limits.lower[i])
                          ? limits.upper[i] - limits.lower[i]
                          : 1.0;
  if (v_ratio > 1.0 + kRelativeTolerance) note(check, limits, i, t, "velocity", v);
  if (a_ratio > 1.0 + kRelativeTolerance) note(check, limits, i, t, "acceleration", a);
  if (margin < -kRelativeTolerance * span) note(check, limits, i, t, "position", q);
}

}  // namespace

JointTrajectory::JointTrajectory(Eigen::VectorXd knots, const JointVector& q0,
                                 const JointVector& v0, Eigen::MatrixXd accelerations)
    : knots_(std::move(knots)), a_(std::move(accelerations)) {
  const Eigen::Index n = q0.size();
  const Eigen::Index N = a_.cols();
  if (v0.size() != n || a_.rows() != n || knots_.size() != N + 1) {
    throw std::invalid_argument("JointTrajectory: sizes of knots, q0, v0 and accelerations differ");
  }
  if (knots_[0] != 0.0) throw std::invalid_argument("JointTrajectory: first knot must be 0");
  q_.resize(n, N + 1);
  v_.resize(n, N + 1);
  q_.col(0) = q0;
  v_.col(0) = v0;
  for (Eigen::Index k = 0; k < N; ++k) {
    const double h = knots_[k + 1] - knots_[k];
    if (!(h > 0.0)) throw std::invalid_argument("JointTrajectory: knots must increase");
    q_.col(k + 1) = q_.col(k) + h * v_.col(k) + 0.5 * h * h * a_.col(k);
    v_.col(k + 1) = v_.col(k) + h * a_.col(k);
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
    const double acc = a_(i, k);
    if (q != nullptr) q[i] = q_(i, k) + v_(i, k) * dt + 0.5 * acc * dt * dt;
    if (v != nullptr) v[i] = v_(i, k) + acc * dt;
    if (a != nullptr) a[i] = acc;
  }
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
      const double acc = trajectory.accelerations()(i, k);
      const Extremes e = segment_extremes(trajectory.knot_positions()(i, k),
                                          trajectory.knot_velocities()(i, k), acc, h);
      check_value(&check, limits, i, knots[k], e.q_min, e.v_abs, acc);
      check_value(&check, limits, i, knots[k], e.q_max, e.v_abs, acc);
    }
  }
  return check;
}

}  // namespace dockplan::solver
