#include "dockplan/solver/motion/online_step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dockplan/solver/motion/synchronized_profile.hpp"

namespace dockplan::solver {
namespace {

// What braking_safe() forgives of the braking condition, rad (m): the round-off of many steps.
constexpr double kRoundOffSlack = 1e-9;

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

bool finite(const JointVector& v, int n) { return v.size() == n && v.allFinite(); }

// Time-optimal profile of one joint relative to a target moving at constant speed: the error
// e = q − q_t must come to rest at 0 with accelerations ±amax, and its rate ė = q̇ − q̇_t within
// [−cap_neg, cap_pos] (the joint's velocity limit seen from the moving target). The same
// accelerate–cruise–brake shapes as minimum_joint_time(), with the cruise cap of the direction
// travelled.
JointProfile relative_profile(double e0, double w0, double cap_pos, double cap_neg, double amax) {
  JointProfile p;
  p.q0 = e0;
  p.v0 = w0;
  const double delta = -e0;
  const double remaining = delta - w0 * std::abs(w0) / (2.0 * amax);
  if (remaining == 0.0) {  // braking alone lands on the target
    p.vc = w0;
    p.t3 = std::abs(w0) / amax;
    p.a3 = -sign(w0) * amax;
    return p;
  }
  const double direction = sign(remaining);
  const double cap = direction > 0.0 ? cap_pos : cap_neg;
  const double u0 = std::min(direction * w0, cap);
  const double D = direction * delta;
  const double peak = std::sqrt(std::max(0.0, amax * D + 0.5 * u0 * u0));
  const double top = std::min(peak, cap);
  p.vc = direction * top;
  p.t1 = std::max(0.0, (top - u0) / amax);
  p.a1 = direction * amax;
  p.t3 = top / amax;
  p.a3 = -direction * amax;
  if (peak > cap) p.t2 = std::max(0.0, (D - (cap * cap - 0.5 * u0 * u0) / amax) / cap);
  return p;
}

// Displacement over t of a constant-jerk piece from (v, a).
double travel(double v, double a, double j, double t) {
  return v * t + 0.5 * a * t * t + j * t * t * t / 6.0;
}

// The farthest forward travel from speed v >= 0 and acceleration a to rest with |jerk| <= j and
// |a| <= A: ramp the acceleration down to a peak deceleration (held at −A when needed), then back
// up to 0 just as the speed reaches 0. Already braking harder than that needs, the acceleration
// ramps up at once and the speed reaches 0 first.
double jerk_stop_travel(double v, double a, double j, double A) {
  if (v <= 0.0 && a <= 0.0) return 0.0;
  v = std::max(0.0, v);
  if (a < 0.0 && v < a * a / (2.0 * j)) {
    const double t = (-a - std::sqrt(std::max(0.0, a * a - 2.0 * j * v))) / j;
    return travel(v, a, j, t);
  }
  double peak = -std::sqrt(v * j + 0.5 * a * a);
  double t2 = 0.0;
  if (peak < -A) {
    peak = -A;
    t2 = std::max(0.0, (v + (a * a - 2.0 * A * A) / (2.0 * j)) / A);
  }
  const double t1 = std::max(0.0, (a - peak) / j), t3 = -peak / j;
  double d = travel(v, a, -j, t1);
  double w = v + a * t1 - 0.5 * j * t1 * t1;
  d += travel(w, peak, 0.0, t2);
  w += peak * t2;
  d += travel(w, peak, j, t3);
  return d;
}

}  // namespace

std::string_view to_string(OnlineResult result) {
  switch (result) {
    case OnlineResult::kWorking: return "working";
    case OnlineResult::kReached: return "reached";
    case OnlineResult::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

OnlineStep::OnlineStep(const MotionLimits& limits, double nominal_dt_s,
                       const OnlineStepOptions& options)
    : dof_(limits.dof()), nominal_dt_(nominal_dt_s), options_(options) {
  if (!std::isfinite(nominal_dt_s) || nominal_dt_s <= 0.0) {
    throw std::invalid_argument("OnlineStep: nominal_dt_s = " + std::to_string(nominal_dt_s) +
                                ": must be finite and > 0");
  }
  if (dof_ <= 0 || dof_ > kMaxDof) throw std::invalid_argument("OnlineStep: limits without joints");
  if (!(options.max_dt_factor >= 1.0)) {
    throw std::invalid_argument("OnlineStep: max_dt_factor = " +
                                std::to_string(options.max_dt_factor) + ": must be >= 1");
  }
  max_dt_ = nominal_dt_s * options.max_dt_factor;
  // The one place MotionLimits' fields are read.
  for (int i = 0; i < dof_; ++i) {
    lower_[i] = limits.lower()[i];
    upper_[i] = limits.upper()[i];
    vmax_[i] = limits.velocity()[i];
    amax_[i] = limits.acceleration()[i];
    // Braking in steps of dt travels at most a·dt²/8 farther than braking continuously (the last,
    // partial step brakes softer); with every dt <= max_dt this margin keeps the invariant.
    margin_[i] = amax_[i] * max_dt_ * max_dt_ / 8.0;
  }
  if (limits.jerk().size() != 0) {
    if (limits.jerk().size() != dof_) {
      throw std::invalid_argument("OnlineStep: " + std::to_string(limits.jerk().size()) +
                                  " jerk limits for " + std::to_string(dof_) + " joints");
    }
    for (int i = 0; i < dof_; ++i) {
      if (!std::isfinite(limits.jerk()[i]) || limits.jerk()[i] <= 0.0) {
        throw std::invalid_argument("OnlineStep: jerk[" + std::to_string(i) + "] = " +
                                    std::to_string(limits.jerk()[i]) + ": must be finite and > 0");
      }
      jmax_[i] = limits.jerk()[i];
      // The braking ramps switch at cycle boundaries, not at their exact times: each switch can
      // cost up to a cycle of the largest acceleration and of the largest jerk.
      jerk_margin_[i] = margin_[i] + amax_[i] * max_dt_ * max_dt_ + jmax_[i] * max_dt_ * max_dt_ * max_dt_;
    }
    jerk_limited_ = true;
  }
}

double OnlineStep::jerk_stop_distance(int i, double v, double a) const {
  return jerk_stop_travel(v, a, jmax_[i], amax_[i]);
}

// With jerk limits: within the limits, the acceleration can ramp to 0 before the velocity limit,
// and the jerk-limited braking stops before the position limit on the side the joint moves to.
bool OnlineStep::jerk_safe(int i, double q, double v, double a, double slack) const {
  if (!(q >= lower_[i] && q <= upper_[i] && std::abs(v) <= vmax_[i] && std::abs(a) <= amax_[i])) {
    return false;
  }
  const double j = jmax_[i];
  if (a > 0.0 && v + a * a / (2.0 * j) > vmax_[i] + slack) return false;
  if (a < 0.0 && v - a * a / (2.0 * j) < -vmax_[i] - slack) return false;
  if ((v > 0.0 || a > 0.0) && q + jerk_stop_distance(i, v, a) + jerk_margin_[i] > upper_[i] + slack) {
    return false;
  }
  if ((v < 0.0 || a < 0.0) && q - jerk_stop_distance(i, -v, -a) - jerk_margin_[i] < lower_[i] - slack) {
    return false;
  }
  return true;
}

// One cycle with the acceleration ramping linearly from a0 to a1 (|a1 − a0| <= jerk·dt): a1 the
// nearest to a_wanted that keeps jerk_safe(); every bound on a1 is monotone, so a bisection.
OnlineStep::JointState OnlineStep::jerk_joint(int i, double q0, double v0, double a0,
                                              double a_wanted, double dt) const {
  const double j = jmax_[i], A = amax_[i];
  const auto q1 = [&](double a1) { return q0 + v0 * dt + a0 * dt * dt / 2.0 + (a1 - a0) * dt * dt / 6.0; };
  const auto v1 = [&](double a1) { return v0 + 0.5 * (a0 + a1) * dt; };
  const auto upper_ok = [&](double a1) {
    const double q = q1(a1), v = v1(a1);
    if (q > upper_[i] || v > vmax_[i]) return false;
    if (a1 > 0.0 && v + a1 * a1 / (2.0 * j) > vmax_[i]) return false;
    return !((v > 0.0 || a1 > 0.0) && q + jerk_stop_distance(i, v, a1) + jerk_margin_[i] > upper_[i]);
  };
  const auto lower_ok = [&](double a1) {
    const double q = q1(a1), v = v1(a1);
    if (q < lower_[i] || v < -vmax_[i]) return false;
    if (a1 < 0.0 && v - a1 * a1 / (2.0 * j) < -vmax_[i]) return false;
    return !((v < 0.0 || a1 < 0.0) && q - jerk_stop_distance(i, -v, -a1) - jerk_margin_[i] < lower_[i]);
  };
  double lo = std::max(-A, a0 - j * dt);
  double hi = std::min(A, a0 + j * dt);
  if (lo > hi) lo = hi = std::clamp(a0, -A, A);  // a0 beyond the limit (bad input): clamp it
  const double window_lo = lo, window_hi = hi;
  if (!upper_ok(hi)) {
    double bad = hi, good = lo;
    if (upper_ok(lo)) {
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (good + bad);
        (upper_ok(mid) ? good : bad) = mid;
      }
    }
    hi = good;
  }
  if (!lower_ok(lo)) {
    double bad = lo, good = hi;
    if (lower_ok(hi)) {
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (good + bad);
        (lower_ok(mid) ? good : bad) = mid;
      }
    }
    lo = good;
  }
  double a1 = 0.0;
  if (lo <= hi) {
    a1 = std::clamp(std::isfinite(a_wanted) ? a_wanted : 0.0, lo, hi);
  } else {
    // Outside the safe set (a start state that was not in it): brake as hard as the jerk allows.
    a1 = v0 > 0.0 ? window_lo : window_hi;
  }
  a1 = std::clamp(a1, window_lo, window_hi);
  return {std::clamp(q1(a1), lower_[i], upper_[i]), std::clamp(v1(a1), -vmax_[i], vmax_[i]), a1};
}

double OnlineStep::clamp_dt(double dt) const {
  if (!std::isfinite(dt) || dt <= 0.0) return nominal_dt_;
  return std::min(dt, max_dt_);
}

double OnlineStep::braking_distance(int i, double speed) const {
  if (speed <= 0.0) return 0.0;
  if (jerk_limited_) return jerk_stop_distance(i, speed, 0.0) + jerk_margin_[i];
  return speed * speed / (2.0 * amax_[i]) + margin_[i];
}

bool OnlineStep::joint_safe(int i, double q, double v, double slack) const {
  if (!(q >= lower_[i] && q <= upper_[i])) return false;
  if (!(std::abs(v) <= vmax_[i])) return false;
  if (v > 0.0) return q + braking_distance(i, v) <= upper_[i] + slack;
  if (v < 0.0) return q - braking_distance(i, -v) >= lower_[i] - slack;
  return true;
}

bool OnlineStep::braking_safe(const JointVector& q, const JointVector& qd) const {
  if (q.size() != dof_ || qd.size() != dof_) return false;
  for (int i = 0; i < dof_; ++i) {
    // Full braking keeps q + braking distance constant only up to round-off, which accumulates.
    if (!joint_safe(i, q[i], qd[i], kRoundOffSlack)) return false;
  }
  return true;
}

void OnlineStep::make_safe(JointVector* q, JointVector* qd) const {
  q->conservativeResize(dof_);
  qd->conservativeResize(dof_);
  for (int i = 0; i < dof_; ++i) {
    double& p = (*q)[i];
    double& v = (*qd)[i];
    if (!std::isfinite(p)) p = std::isfinite(lower_[i]) && std::isfinite(upper_[i])
                                   ? 0.5 * (lower_[i] + upper_[i]) : 0.0;
    if (!std::isfinite(v)) v = 0.0;
    p = std::clamp(p, lower_[i], upper_[i]);
    v = std::clamp(v, -vmax_[i], vmax_[i]);
    // The largest speed toward the near limit that still brakes in time.
    const double room = v > 0.0 ? upper_[i] - p : p - lower_[i];
    const double allowed = std::sqrt(std::max(0.0, 2.0 * amax_[i] * (room - margin_[i])));
    if (std::abs(v) > allowed) v = sign(v) * allowed;
    if (jerk_limited_ && v != 0.0 && !joint_safe(i, p, v, 0.0)) {
      // The jerk-limited braking is longer: the largest safe speed, by bisection.
      double good = 0.0, bad = std::abs(v);
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (good + bad);
        (joint_safe(i, p, sign(v) * mid, 0.0) ? good : bad) = mid;
      }
      v = sign(v) * good;
    }
  }
}

OnlineStep::JointState OnlineStep::brake_joint(int i, double q0, double v0, double dt) const {
  const double a = -sign(v0) * std::min(amax_[i], std::abs(v0) / dt);
  return safe_constant_acceleration(i, q0, v0, a, dt);
}

// The constant acceleration over dt nearest a_wanted that keeps |a|, |q̇| and the braking
// invariant; both braking conditions are monotone in a, so each bound is a bisection.
OnlineStep::JointState OnlineStep::safe_constant_acceleration(int i, double q0, double v0,
                                                              double a_wanted, double dt) const {
  const auto q1 = [&](double a) { return q0 + v0 * dt + 0.5 * a * dt * dt; };
  const auto v1 = [&](double a) { return v0 + a * dt; };
  const auto upper_ok = [&](double a) {
    return q1(a) <= upper_[i] && q1(a) + braking_distance(i, v1(a)) <= upper_[i];
  };
  const auto lower_ok = [&](double a) {
    return q1(a) >= lower_[i] && q1(a) - braking_distance(i, -v1(a)) >= lower_[i];
  };
  double lo = std::max(-amax_[i], (-vmax_[i] - v0) / dt);
  double hi = std::min(amax_[i], (vmax_[i] - v0) / dt);
  if (!upper_ok(hi)) {
    double bad = hi, good = lo;
    if (upper_ok(lo)) {
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (good + bad);
        (upper_ok(mid) ? good : bad) = mid;
      }
    }
    hi = good;
  }
  if (!lower_ok(lo)) {
    double bad = lo, good = hi;
    if (lower_ok(hi)) {
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (good + bad);
        (lower_ok(mid) ? good : bad) = mid;
      }
    }
    lo = good;
  }
  // Empty only for a start state outside the invariant: brake, and clamp what comes out.
  double a = lo <= hi ? std::clamp(std::isfinite(a_wanted) ? a_wanted : 0.0, lo, hi)
                      : -sign(v0) * amax_[i];
  a = std::clamp(a, -amax_[i], amax_[i]);
  JointState s{std::clamp(q1(a), lower_[i], upper_[i]), std::clamp(v1(a), -vmax_[i], vmax_[i]), a};
  return s;
}

OnlineStep::JointState OnlineStep::step_joint(int i, double q0, double v0, double qt, double vt,
                                              double dt, bool* filtered) const {
  qt = std::clamp(qt, lower_[i], upper_[i]);
  const double vcap = options_.target_speed_fraction * vmax_[i];
  vt = std::clamp(vt, -vcap, vcap);
  // A target moving toward a limit must itself be able to stop before it.
  const double room = vt > 0.0 ? upper_[i] - qt : qt - lower_[i];
  const double stoppable = std::sqrt(std::max(0.0, 2.0 * amax_[i] * room));
  if (std::abs(vt) > stoppable) vt = sign(vt) * stoppable;

  const JointProfile p =
      relative_profile(q0 - qt, v0 - vt, vmax_[i] - vt, vmax_[i] + vt, amax_[i]);
  double e = 0.0, w = 0.0, a = 0.0;
  p.sample(dt, &e, &w, &a);
  JointState s{qt + vt * dt + e, vt + w, a};
  if (std::isfinite(s.q) && std::isfinite(s.v) && std::abs(s.a) <= amax_[i] &&
      std::abs(s.v - v0) <= amax_[i] * dt * (1.0 + 1e-12) && joint_safe(i, s.q, s.v, 0.0)) {
    return s;
  }
  *filtered = true;
  return safe_constant_acceleration(i, q0, v0, (s.v - v0) / dt, dt);
}

void OnlineStep::hold(const JointVector& q, const JointVector& qd, double dt_s,
                      OnlineOutput* output) {
  hold(q, qd, has_last_ ? last_qdd_ : JointVector::Zero(dof_), dt_s, output);
}

void OnlineStep::hold(const JointVector& q, const JointVector& qd, const JointVector& qdd,
                      double dt_s, OnlineOutput* output) {
  const double dt = clamp_dt(dt_s);
  JointVector q0 = q, v0 = qd;
  if (!finite(q0, dof_) || !finite(v0, dof_)) {
    if (has_last_) {
      q0 = last_q_;
      v0 = last_qd_;
    } else {
      make_safe(&q0, &v0);
    }
  }
  output->q.resize(dof_);
  output->qd.resize(dof_);
  output->qdd.resize(dof_);
  const bool qdd_ok = finite(qdd, dof_);
  for (int i = 0; i < dof_; ++i) {
    JointState s;
    if (jerk_limited_) {
      const double a0 = qdd_ok ? qdd[i] : (has_last_ ? last_qdd_[i] : 0.0);
      // Along the curve a = −sign(v)·sqrt(2 j |v|): the acceleration reaches 0 with the speed.
      const double a_wanted =
          std::clamp(-sign(v0[i]) * std::sqrt(2.0 * jmax_[i] * std::abs(v0[i])), -amax_[i], amax_[i]);
      s = jerk_joint(i, q0[i], v0[i], a0, a_wanted, dt);
    } else {
      s = brake_joint(i, q0[i], v0[i], dt);
    }
    output->q[i] = s.q;
    output->qd[i] = s.v;
    output->qdd[i] = s.a;
  }
  output->filtered_joints = 0;
  last_q_ = output->q;
  last_qd_ = output->qd;
  last_qdd_ = output->qdd;
  has_last_ = true;
}

OnlineResult OnlineStep::update(const OnlineInput& input, OnlineOutput* output) {
  const bool state_ok = finite(input.q, dof_) && finite(input.qd, dof_);
  const bool target_ok = finite(input.target_q, dof_) && finite(input.target_qd, dof_);
  const bool dt_ok = std::isfinite(input.dt_s) && input.dt_s > 0.0;
  if (!state_ok || !target_ok || !dt_ok) {
    hold(input.q, input.qd, input.qdd, input.dt_s, output);
    output->result = OnlineResult::kInvalidInput;
    return output->result;
  }
  const double dt = clamp_dt(input.dt_s);
  output->q.resize(dof_);
  output->qd.resize(dof_);
  output->qdd.resize(dof_);
  int filtered = 0;
  bool reached = true;
  const bool qdd_ok = finite(input.qdd, dof_);
  for (int i = 0; i < dof_; ++i) {
    bool joint_filtered = false;
    JointState s;
    if (!jerk_limited_) {
      s = step_joint(i, input.q[i], input.qd[i], input.target_q[i], input.target_qd[i], dt,
                     &joint_filtered);
    } else {
      const double a0 = qdd_ok ? input.qdd[i] : (has_last_ ? last_qdd_[i] : 0.0);
      // A cascade the jerk filter can follow instead of the jerk-free bang-bang profile (whose
      // switches a ramping acceleration overshoots into a limit cycle): the velocity wanted is
      // the target's plus one closing the error, along a braking curve at half the acceleration
      // limit far away (room for the ramps) and linear near the target; the acceleration wanted
      // closes the velocity error at a rate the jerk allows. k_v = 4 k_p: critically damped.
      const double vcap = options_.target_speed_fraction * vmax_[i];
      const double vt = std::clamp(input.target_qd[i], -vcap, vcap);
      const double e = input.q[i] - std::clamp(input.target_q[i], lower_[i], upper_[i]);
      const double kv = std::min(0.5 * jmax_[i] / amax_[i], 0.3 / dt);
      const double kp = 0.25 * kv;
      const double closing = std::min(std::sqrt(amax_[i] * std::abs(e)), kp * std::abs(e));
      const double v_wanted = std::clamp(vt - sign(e) * closing, -vcap, vcap);
      const double a_wanted = std::clamp(kv * (v_wanted - input.qd[i]), -amax_[i], amax_[i]);
      s = jerk_joint(i, input.q[i], input.qd[i], a0, a_wanted, dt);
      joint_filtered = std::abs(s.a - a_wanted) > 1e-12;
    }
    output->q[i] = s.q;
    output->qd[i] = s.v;
    output->qdd[i] = s.a;
    filtered += joint_filtered ? 1 : 0;
    const double qt_next = std::clamp(input.target_q[i] + input.target_qd[i] * dt, lower_[i],
                                      upper_[i]);
    reached = reached && std::abs(s.q - qt_next) <= options_.reached_tolerance &&
              std::abs(s.v - input.target_qd[i]) <= options_.reached_tolerance;
  }
  output->filtered_joints = filtered;
  output->result = reached ? OnlineResult::kReached : OnlineResult::kWorking;
  last_q_ = output->q;
  last_qd_ = output->qd;
  last_qdd_ = output->qdd;
  has_last_ = true;
  return output->result;
}

}  // namespace dockplan::solver
