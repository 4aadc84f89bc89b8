// The online limit step: rest to rest it takes the analytic synchronized time (within a tick), it
// follows a moving target without stopping, and over random states, targets and garbage inputs no
// output ever leaves a limit or the braking-safe set, or carries a NaN.

#include "dockplan/solver/motion/online_step.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "motion_arm.hpp"

namespace dockplan::solver {
namespace {

using testing::motion_limits;
using testing::random_q;

constexpr double kDt = 0.01;

OnlineInput input_from(const JointVector& q, const JointVector& qd, const JointVector& target,
                       const JointVector& target_qd, double dt = kDt) {
  OnlineInput in;
  in.q = q;
  in.qd = qd;
  in.qdd = JointVector::Zero(q.size());
  in.target_q = target;
  in.target_qd = target_qd;
  in.dt_s = dt;
  return in;
}

// Every output limit, and the implied acceleration between two outputs.
void expect_within_limits(const MotionLimits& L, const JointVector& v_before, const OnlineOutput& out,
                          double dt) {
  for (int i = 0; i < L.dof(); ++i) {
    ASSERT_TRUE(std::isfinite(out.q[i]) && std::isfinite(out.qd[i]) && std::isfinite(out.qdd[i]));
    ASSERT_GE(out.q[i], L.lower()[i]);
    ASSERT_LE(out.q[i], L.upper()[i]);
    ASSERT_LE(std::abs(out.qd[i]), L.velocity()[i] * (1.0 + 1e-12));
    ASSERT_LE(std::abs(out.qdd[i]), L.acceleration()[i] * (1.0 + 1e-12));
    ASSERT_LE(std::abs(out.qd[i] - v_before[i]), L.acceleration()[i] * dt * (1.0 + 1e-9) + 1e-12)
        << "joint " << i;
  }
}

TEST(OnlineStep, RestToRestTakesTheSynchronizedTimeWithinATick) {
  const MotionLimits& L = motion_limits();
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q0 = random_q(rng, 0.9);
    const JointVector qf = random_q(rng, 0.9);
    MotionInput request;
    request.q0 = q0;
    request.qf = qf;
    SynchronizedProfile profile;
    ASSERT_EQ(synchronized_profile(L, request, &profile), MotionResult::kOk);

    OnlineStep step(L, kDt);
    const JointVector zero = JointVector::Zero(L.dof());
    OnlineInput in = input_from(q0, zero, qf, zero);
    OnlineOutput out;
    int ticks = 0;
    while (step.update(in, &out) != OnlineResult::kReached && ticks < 100000) {
      ++ticks;
      in.q = out.q;
      in.qd = out.qd;
    }
    ++ticks;
    EXPECT_NEAR(ticks * kDt, profile.duration(), kDt * (1.0 + 1e-6)) << "trial " << trial;
    EXPECT_LT((out.q - qf).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(OnlineStep, FollowsAMovingTargetWithoutStopping) {
  const MotionLimits& L = motion_limits();
  OnlineStep step(L, kDt);
  JointVector target = JointVector::Zero(L.dof());
  JointVector target_qd = JointVector::Constant(L.dof(), 0.1);  // below every velocity limit
  JointVector q = JointVector::Constant(L.dof(), -0.3);
  JointVector qd = JointVector::Zero(L.dof());
  OnlineOutput out;
  double least_speed_after_start = std::numeric_limits<double>::infinity();
  OnlineResult last = OnlineResult::kWorking;
  for (int k = 0; k < 600; ++k) {
    last = step.update(input_from(q, qd, target, target_qd), &out);
    expect_within_limits(L, qd, out, kDt);
    q = out.q;
    qd = out.qd;
    target += target_qd * kDt;
    if (k > 10) least_speed_after_start = std::min(least_speed_after_start, qd.minCoeff());
  }
  EXPECT_EQ(last, OnlineResult::kReached);
  EXPECT_LT((q - target).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(qd[0], 0.1, 1e-9);
  // Catching up from behind it never stops (the stop-and-go of zero-velocity targets).
  EXPECT_GT(least_speed_after_start, 0.05);
}

TEST(OnlineStep, BrakesBeforeThePositionLimitForATargetRunningIntoIt) {
  const MotionLimits& L = motion_limits();
  OnlineStep step(L, kDt);
  JointVector q = JointVector::Zero(L.dof());
  JointVector qd = JointVector::Zero(L.dof());
  JointVector target = L.upper();
  JointVector target_qd = L.velocity();  // still pushing at the limit
  OnlineOutput out;
  for (int k = 0; k < 2000; ++k) {
    step.update(input_from(q, qd, target, target_qd), &out);
    expect_within_limits(L, qd, out, kDt);
    ASSERT_TRUE(step.braking_safe(out.q, out.qd)) << "tick " << k;
    q = out.q;
    qd = out.qd;
  }
  EXPECT_LT((q - L.upper()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(OnlineStep, NonFiniteTargetOrDtHoldsWithACode) {
  const MotionLimits& L = motion_limits();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  OnlineStep step(L, kDt);
  JointVector q = JointVector::Zero(L.dof());
  JointVector qd = 0.5 * L.velocity();
  JointVector target = JointVector::Constant(L.dof(), nan);
  OnlineOutput out;
  EXPECT_EQ(step.update(input_from(q, qd, target, JointVector::Zero(L.dof())), &out),
            OnlineResult::kInvalidInput);
  expect_within_limits(L, qd, out, kDt);
  EXPECT_LT(out.qd.cwiseAbs().maxCoeff(), qd.cwiseAbs().maxCoeff());  // decelerating
  EXPECT_EQ(step.update(input_from(q, qd, q, qd, inf), &out), OnlineResult::kInvalidInput);
  expect_within_limits(L, qd, out, kDt);
  EXPECT_EQ(step.update(input_from(q, qd, q, qd, -1.0), &out), OnlineResult::kInvalidInput);
  JointVector short_target = JointVector::Zero(L.dof() - 1);
  EXPECT_EQ(step.update(input_from(q, qd, short_target, short_target), &out),
            OnlineResult::kInvalidInput);
  // A NaN current state brakes from the last output instead.
  const JointVector last_q = out.q;
  EXPECT_EQ(step.update(input_from(JointVector::Constant(L.dof(), nan), qd, q, qd), &out),
            OnlineResult::kInvalidInput);
  EXPECT_LT((out.q - last_q).cwiseAbs().maxCoeff(), L.velocity().maxCoeff() * kDt);
}

// Random safe start states, random targets (some NaN, some far outside the limits, some moving
// fast), random cycle times: 200 runs of 500 steps, every output checked.
TEST(OnlineStep, RandomInputsNeverLeaveALimit) {
  const MotionLimits& L = motion_limits();
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long long steps = 0;
  for (int run = 0; run < 200; ++run) {
    OnlineStep step(L, kDt);
    JointVector q = random_q(rng, 1.0);
    JointVector qd = JointVector::Zero(L.dof());
    for (int i = 0; i < L.dof(); ++i) qd[i] = (2.0 * unit(rng) - 1.0) * L.velocity()[i];
    step.make_safe(&q, &qd);
    ASSERT_TRUE(step.braking_safe(q, qd));
    JointVector target = random_q(rng, 1.4);
    JointVector target_qd = JointVector::Zero(L.dof());
    for (int k = 0; k < 500; ++k, ++steps) {
      const double r = unit(rng);
      if (r < 0.05) target = random_q(rng, 1.4);  // jumps, sometimes beyond the limits
      if (r < 0.02) target[static_cast<int>(unit(rng) * L.dof()) % L.dof()] = nan;
      if (r > 0.97) {
        for (int i = 0; i < L.dof(); ++i) target_qd[i] = (4.0 * unit(rng) - 2.0) * L.velocity()[i];
      }
      const double dt = unit(rng) < 0.01 ? (unit(rng) < 0.5 ? nan : 1.0) : kDt * (0.5 + unit(rng));
      OnlineOutput out;
      step.update(input_from(q, qd, target, target_qd, dt), &out);
      const double used_dt = std::isfinite(dt) && dt > 0.0 ? std::min(dt, 4.0 * kDt) : kDt;
      expect_within_limits(L, qd, out, used_dt);
      ASSERT_TRUE(step.braking_safe(out.q, out.qd)) << "run " << run << " step " << k;
      q = out.q;
      qd = out.qd;
      if (!target.allFinite()) target = random_q(rng, 1.0);
    }
  }
  EXPECT_EQ(steps, 100000);
}

// Jerk limits at jerk_ratio × the acceleration limits.
MotionLimits jerk_limits(double jerk_ratio) {
  return motion_limits().WithJerk(jerk_ratio * motion_limits().acceleration());
}

// With jerk limits, over random states, moving and jumping targets (sometimes beyond the limits
// or NaN) and jittering, NaN or late dt: no output leaves a position, velocity, acceleration or
// jerk limit (the acceleration changes by at most jerk·dt per cycle), or carries a NaN.
TEST(OnlineStep, JerkLimitedRandomInputsNeverLeaveALimit) {
  std::mt19937_64 rng(2025);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long long steps = 0;
  for (const double ratio : {2.0, 10.0, 50.0}) {
    const MotionLimits L = jerk_limits(ratio);
    for (int run = 0; run < 100; ++run) {
      OnlineStep step(L, kDt);
      ASSERT_TRUE(step.jerk_limited());
      JointVector q = random_q(rng, 1.0);
      JointVector qd = JointVector::Zero(L.dof());
      for (int i = 0; i < L.dof(); ++i) qd[i] = (2.0 * unit(rng) - 1.0) * L.velocity()[i];
      step.make_safe(&q, &qd);
      JointVector qdd = JointVector::Zero(L.dof());
      JointVector target = random_q(rng, 1.4);
      JointVector target_qd = JointVector::Zero(L.dof());
      for (int k = 0; k < 500; ++k, ++steps) {
        const double r = unit(rng);
        if (r < 0.05) target = random_q(rng, 1.4);
        if (r < 0.02) target[static_cast<int>(unit(rng) * L.dof()) % L.dof()] = nan;
        if (r > 0.97) {
          for (int i = 0; i < L.dof(); ++i) target_qd[i] = (4.0 * unit(rng) - 2.0) * L.velocity()[i];
        }
        const double dt = unit(rng) < 0.01 ? (unit(rng) < 0.5 ? nan : 1.0) : kDt * (0.5 + unit(rng));
        OnlineInput in = input_from(q, qd, target, target_qd, dt);
        in.qdd = qdd;
        OnlineOutput out;
        if (unit(rng) < 0.02) {
          step.hold(q, qd, qdd, dt, &out);
        } else {
          step.update(in, &out);
        }
        const double used_dt = std::isfinite(dt) && dt > 0.0 ? std::min(dt, 4.0 * kDt) : kDt;
        expect_within_limits(L, qd, out, used_dt);
        for (int i = 0; i < L.dof(); ++i) {
          ASSERT_LE(std::abs(out.qdd[i] - qdd[i]), L.jerk()[i] * used_dt * (1.0 + 1e-9))
              << "ratio " << ratio << " run " << run << " step " << k << " joint " << i;
        }
        q = out.q;
        qd = out.qd;
        qdd = out.qdd;
        if (!target.allFinite()) target = random_q(rng, 1.0);
      }
    }
  }
  EXPECT_EQ(steps, 150000);
}

// A target running into a position limit at full speed: the jerk-limited braking (longer than
// the acceleration-limited one) still stops the joint inside the limit, the jerk kept.
TEST(OnlineStep, JerkLimitedBrakesBeforeThePositionLimit) {
  const MotionLimits L = jerk_limits(5.0);
  OnlineStep step(L, kDt);
  const int n = L.dof();
  JointVector q = 0.5 * (L.lower() + L.upper()), qd = JointVector::Zero(n), qdd = JointVector::Zero(n);
  const JointVector target_qd = 0.95 * L.velocity();
  double closest = 1e300;
  for (int k = 0; k < 3000; ++k) {
    OnlineInput in = input_from(q, qd, L.upper(), target_qd);
    in.qdd = qdd;
    OnlineOutput out;
    step.update(in, &out);
    expect_within_limits(L, qd, out, kDt);
    for (int i = 0; i < n; ++i) {
      ASSERT_LE(std::abs(out.qdd[i] - qdd[i]), L.jerk()[i] * kDt * (1.0 + 1e-9));
      closest = std::min(closest, L.upper()[i] - out.q[i]);
    }
    q = out.q;
    qd = out.qd;
    qdd = out.qdd;
  }
  EXPECT_GE(closest, 0.0);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-6);  // at rest at the limit
}

// Rest to rest with jerk limits the joints settle on the target (no limit cycle), later than
// the jerk-free synchronized time.
TEST(OnlineStep, JerkLimitedRestToRestSettles) {
  const MotionLimits L = jerk_limits(10.0);
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const JointVector q0 = random_q(rng, 0.9), qf = random_q(rng, 0.9);
    OnlineStep step(L, kDt);
    const int n = L.dof();
    JointVector q = q0, qd = JointVector::Zero(n), qdd = JointVector::Zero(n);
    int k = 0;
    for (; k < 2000; ++k) {
      OnlineInput in = input_from(q, qd, qf, JointVector::Zero(n));
      in.qdd = qdd;
      OnlineOutput out;
      step.update(in, &out);
      q = out.q;
      qd = out.qd;
      qdd = out.qdd;
      if ((q - qf).cwiseAbs().maxCoeff() < 1e-6 && qd.cwiseAbs().maxCoeff() < 1e-6 &&
          qdd.cwiseAbs().maxCoeff() < 1e-6) {
        break;
      }
    }
    EXPECT_LT(k, 2000) << "trial " << trial << ": error " << (q - qf).cwiseAbs().maxCoeff();
  }
}

}  // namespace
}  // namespace dockplan::solver
