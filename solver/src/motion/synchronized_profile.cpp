#include "dockplan/solver/motion/synchronized_profile.hpp"

#include <algorithm>
#include <cmath>

namespace dockplan::solver {
namespace {

// Relative round-off accepted when a requested duration sits at a joint's minimum time.
constexpr double kTimeSlack = 1e-9;

double sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// Distance covered in T by the three-phase profile with cruise speed vc (see JointProfile).
double distance(double v0, double vc, double amax, double T) {
  const double t1 = std::abs(vc - v0) / amax;
  const double t3 = std::abs(vc) / amax;
  const double t2 = std::max(0.0, T - t1 - t3);
  return 0.5 * (v0 + vc) * t1 + vc * t2 + 0.5 * vc * t3;
}

// Rest to rest the cruise speed has a closed form: |Δ| = vc (T - vc/amax).
double rest_cruise_speed(double delta, double amax, double T) {
  const double disc = std::max(0.0, amax * amax * T * T - 4.0 * amax * std::abs(delta));
  return sign(delta) * 0.5 * (amax * T - std::sqrt(disc));
}

// From a moving start the distance is monotone in vc (dD/dvc = t2 >= 0): bisect on the speeds
// whose accelerate and brake phases fit in T.
bool moving_cruise_speed(double v0, double delta, double vmax, double amax, double T, double* vc) {
  double lo = std::max(-vmax, 0.5 * (v0 - amax * T));
  double hi = std::min(vmax, 0.5 * (v0 + amax * T));
  if (lo > hi) return false;
  const double tolerance = kTimeSlack * (std::abs(delta) + vmax * T) + 1e-12;
  if (delta < distance(v0, lo, amax, T) - tolerance) return false;
  if (delta > distance(v0, hi, amax, T) + tolerance) return false;
  for (int iteration = 0; iteration < 80 && hi - lo > 1e-15 * vmax; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (distance(v0, mid, amax, T) < delta ? lo : hi) = mid;
  }
  *vc = 0.5 * (lo + hi);
  return true;
}

}  // namespace

void JointProfile::sample(double t, double* q, double* v, double* a) const {
  double p = q0;
  double s = v0;
  const double phase_t[3] = {t1, t2, t3};
  const double phase_a[3] = {a1, 0.0, a3};
  double acceleration = 0.0;
  double left = std::max(0.0, t);
  for (int k = 0; k < 3; ++k) {
    const double dt = std::min(left, phase_t[k]);
    const double speed = k == 1 ? vc : s;
    const double accel = k == 1 ? 0.0 : phase_a[k];
    p += speed * dt + 0.5 * accel * dt * dt;
    s = speed + accel * dt;
    if (left <= phase_t[k] && left > 0.0) acceleration = accel;
    left -= dt;
    if (left <= 0.0) break;
  }
  // After the last phase the joint rests; a round-off remainder of speed is not motion.
  if (t >= duration()) s = 0.0;
  if (q != nullptr) *q = p;
  if (v != nullptr) *v = s;
  if (a != nullptr) *a = acceleration;
}

double minimum_joint_time(double q0, double v0, double qf, double vmax, double amax) {
  const double delta = qf - q0;
  const double stop = v0 * std::abs(v0) / (2.0 * amax);
  const double remaining = delta - stop;
  if (remaining == 0.0) return std::abs(v0) / amax;
  // Work in the direction the joint must finally travel: u0 is v0 along it, D the signed distance.
  const double direction = sign(remaining);
  const double u0 = direction * v0;
  const double D = direction * delta;
  const double peak = std::sqrt(amax * D + 0.5 * u0 * u0);
  if (peak <= vmax) return (2.0 * peak - u0) / amax;
  const double ramps = (vmax * vmax - 0.5 * u0 * u0) / amax;
  return (2.0 * vmax - u0) / amax + (D - ramps) / vmax;
}

bool stretched_joint_profile(double q0, double v0, double qf, double vmax, double amax, double T,
                             JointProfile* profile) {
  const double delta = qf - q0;
  const double t_min = minimum_joint_time(q0, v0, qf, vmax, amax);
  if (T < t_min * (1.0 - kTimeSlack) - 1e-12) return false;
  T = std::max(T, t_min);
  double vc = 0.0;
  if (v0 == 0.0) {
    vc = std::clamp(rest_cruise_speed(delta, amax, T), -vmax, vmax);
  } else if (!moving_cruise_speed(v0, delta, vmax, amax, T, &vc)) {
    return false;
  }
  profile->q0 = q0;
  profile->v0 = v0;
  profile->vc = vc;
  profile->t1 = std::abs(vc - v0) / amax;
  profile->a1 = sign(vc - v0) * amax;
  profile->t3 = std::abs(vc) / amax;
  profile->a3 = -sign(vc) * amax;
  profile->t2 = std::max(0.0, T - profile->t1 - profile->t3);
  return true;
}

void SynchronizedProfile::sample(double t, double* q, double* v, double* a) const {
  for (int i = 0; i < dof_; ++i) {
    joint(i).sample(t, q != nullptr ? q + i : nullptr, v != nullptr ? v + i : nullptr,
                    a != nullptr ? a + i : nullptr);
  }
}

MotionResult synchronized_profile(const MotionLimits& limits, const MotionInput& input,
                                  SynchronizedProfile* profile, std::string* message,
                                  double min_duration_s) {
  if (validate(limits, input, message) != MotionResult::kOk) return MotionResult::kInvalidInput;
  if (input.vf.size() != 0 && !input.vf.isZero()) {
    if (message != nullptr) *message = "vf: the analytic profile ends at rest; vf must be zero";
    return MotionResult::kInvalidInput;
  }
  const int n = limits.dof();
  const bool moving = input.v0.size() != 0;
  profile->dof_ = n;
  profile->duration_ = 0.0;
  profile->limiting_joint_ = 0;
  for (int i = 0; i < n; ++i) {
    const double t = minimum_joint_time(input.q0[i], moving ? input.v0[i] : 0.0, input.qf[i],
                                        limits.velocity()[i], limits.acceleration()[i]);
    if (t > profile->duration_) {
      profile->duration_ = t;
      profile->limiting_joint_ = i;
    }
  }
  const double duration = std::max(profile->duration_, min_duration_s);
  for (int i = 0; i < n; ++i) {
    JointProfile& joint = profile->joints_[static_cast<std::size_t>(i)];
    if (!stretched_joint_profile(input.q0[i], moving ? input.v0[i] : 0.0, input.qf[i],
                                 limits.velocity()[i], limits.acceleration()[i], duration, &joint)) {
      // Cannot happen for validated input (every T >= the minimum time is reachable); say so
      // rather than return a profile that misses its target.
      if (message != nullptr) {
        *message = "joint " + limits.names()[static_cast<std::size_t>(i)] +
                   ": no profile of the synchronized duration";
      }
      return MotionResult::kInvalidInput;
    }
  }
  profile->duration_ = duration;
  return MotionResult::kOk;
}

}  // namespace dockplan::solver
