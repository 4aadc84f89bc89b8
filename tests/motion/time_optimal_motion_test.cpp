#include "dockplan/solver/motion/time_optimal_motion.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "motion_arm.hpp"

namespace dockplan::solver {
namespace {

using testing::motion_limits;
using testing::random_q;
using testing::uniform_limits;

// Independent of check_limits(): resample at many evenly spaced times and compare each value
// with its limit directly.
void expect_within_limits_densely(const MotionLimits& L, const JointTrajectory& trajectory) {
  const int n = L.dof();
  JointVector q(n), v(n), a(n);
  constexpr int kSamples = 5000;
  for (int s = 0; s <= kSamples; ++s) {
    const double t = trajectory.duration() * s / kSamples;
    trajectory.sample(t, q.data(), v.data(), a.data());
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(q[i], L.lower()[i]) << "joint " << i << " t " << t;
      ASSERT_LE(q[i], L.upper()[i]) << "joint " << i << " t " << t;
      ASSERT_LE(std::abs(v[i]), L.velocity()[i]) << "joint " << i << " t " << t;
      ASSERT_LE(std::abs(a[i]), L.acceleration()[i]) << "joint " << i << " t " << t;
    }
  }
}

void expect_reaches(const JointTrajectory& trajectory, const JointVector& qf, const JointVector& vf) {
  JointVector q(qf.size()), v(qf.size());
  trajectory.sample(trajectory.duration(), q.data(), v.data(), nullptr);
  EXPECT_LT((q - qf).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((v - vf).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(TimeOptimalMotion, RestToRestMatchesTheAnalyticOptimumAndKeepsLimitsEverywhere) {
  const MotionLimits& L = motion_limits();
  TimeOptimalMotion motion(L);
  std::mt19937_64 rng(21);
  for (int c = 0; c < 40; ++c) {
    const MotionInput in{random_q(rng), {}, random_q(rng), {}};
    MotionOutput out;
    ASSERT_EQ(motion.solve(in, &out), MotionResult::kOk) << "case " << c << ": " << out.message;
    const double gap = (out.duration_s - out.analytic_s) / out.analytic_s;
    // Never faster than the true optimum (beyond the 1e-6 limit margin), never far slower.
    EXPECT_GT(gap, -1e-7) << "case " << c;
    EXPECT_LT(gap, 1e-4) << "case " << c;
    EXPECT_TRUE(out.limits.ok) << out.limits.violation;
    expect_within_limits_densely(L, out.trajectory);
    expect_reaches(out.trajectory, in.qf, JointVector::Zero(L.dof()));
  }
}

TEST(TimeOptimalMotion, UniformMeshStaysWithinOnePercent) {
  const MotionLimits& L = motion_limits();
  TimeOptimalOptions options;
  options.mesh = MeshPolicy::kUniform;
  options.segments = 32;
  TimeOptimalMotion motion(L, options);
  std::mt19937_64 rng(22);
  for (int c = 0; c < 15; ++c) {
    const MotionInput in{random_q(rng), {}, random_q(rng), {}};
    MotionOutput out;
    ASSERT_EQ(motion.solve(in, &out), MotionResult::kOk) << out.message;
    const double gap = (out.duration_s - out.analytic_s) / out.analytic_s;
    EXPECT_GT(gap, -1e-7);
    EXPECT_LT(gap, 0.01);
    expect_within_limits_densely(L, out.trajectory);
  }
}

TEST(TimeOptimalMotion, FromAMovingStartNeverBeatsTheAnalyticBound) {
  const MotionLimits& L = motion_limits();
  TimeOptimalMotion motion(L);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < 20; ++c) {
    MotionInput in{random_q(rng, 0.7), JointVector(L.dof()), random_q(rng, 0.7), {}};
    for (int i = 0; i < L.dof(); ++i) in.v0[i] = 0.8 * unit(rng) * L.velocity()[i];
    MotionOutput out;
    ASSERT_EQ(motion.solve(in, &out), MotionResult::kOk) << "case " << c << ": " << out.message;
    EXPECT_GE(out.duration_s, out.analytic_s * (1.0 - 1e-7));
    expect_within_limits_densely(L, out.trajectory);
    expect_reaches(out.trajectory, in.qf, JointVector::Zero(L.dof()));
    JointVector v(L.dof());
    out.trajectory.sample(0.0, nullptr, v.data(), nullptr);
    EXPECT_LT((v - in.v0).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(TimeOptimalMotion, ArrivesWithARequestedVelocity) {
  const MotionLimits& L = motion_limits();
  TimeOptimalMotion motion(L);
  const int n = L.dof();
  MotionInput in{JointVector::Zero(n), {}, JointVector::Constant(n, 0.6), JointVector::Constant(n, 0.3)};
  MotionOutput out;
  ASSERT_EQ(motion.solve(in, &out), MotionResult::kOk) << out.message;
  expect_reaches(out.trajectory, in.qf, in.vf);
  expect_within_limits_densely(L, out.trajectory);
  // Arriving while still moving is faster than having to stop.
  EXPECT_LT(out.duration_s, out.analytic_s);
}

TEST(TimeOptimalMotion, ZeroMoveIsImmediate) {
  const int n = motion_limits().dof();
  TimeOptimalMotion motion(motion_limits());
  MotionOutput out;
  ASSERT_EQ(motion.solve({JointVector::Constant(n, 0.1), {}, JointVector::Constant(n, 0.1), {}}, &out),
            MotionResult::kOk);
  EXPECT_EQ(out.duration_s, 0.0);
  EXPECT_EQ(out.trajectory.segments(), 0);
}

TEST(TimeOptimalMotion, OneJointDominates) {
  const MotionLimits& L = motion_limits();
  TimeOptimalMotion motion(L);
  MotionInput in{JointVector::Zero(5), {}, JointVector::Zero(5), {}};
  in.qf[0] = 2.4;   // slew: trapezoid 2.4/0.8 + 0.8/2 = 3.4 s
  in.qf[4] = 0.05;  // wrist roll: a short triangle, stretched
  MotionOutput out;
  ASSERT_EQ(motion.solve(in, &out), MotionResult::kOk) << out.message;
  EXPECT_NEAR(out.analytic_s, 3.4, 1e-12);
  EXPECT_NEAR(out.duration_s, 3.4, 3.4 * 1e-5);
  expect_reaches(out.trajectory, in.qf, JointVector::Zero(5));
}

TEST(TimeOptimalMotion, CondensedAndFullStateFormulationsAgree) {
  const MotionLimits& L = motion_limits();
  TimeOptimalOptions full_state;
  full_state.formulation = Formulation::kFullState;
  TimeOptimalMotion condensed(L), reference(L, full_state);
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int c = 0; c < 20; ++c) {
    MotionInput in{random_q(rng, 0.7), JointVector::Zero(L.dof()), random_q(rng, 0.7), {}};
    // Every other case from a moving start: the optimum is then not the analytic profile.
    for (int i = 0; c % 2 == 1 && i < L.dof(); ++i) in.v0[i] = 0.6 * unit(rng) * L.velocity()[i];
    MotionOutput a, b;
    ASSERT_EQ(condensed.solve(in, &a), MotionResult::kOk) << "case " << c << ": " << a.message;
    ASSERT_EQ(reference.solve(in, &b), MotionResult::kOk) << "case " << c << ": " << b.message;
    EXPECT_NEAR(a.duration_s, b.duration_s, 1e-5 * b.duration_s) << "case " << c;
    EXPECT_GE(a.solves, 1);
    expect_within_limits_densely(L, a.trajectory);
    expect_reaches(a.trajectory, in.qf, JointVector::Zero(L.dof()));
  }
}

TEST(TimeOptimalMotion, CondensedAddsPositionRowsWhenAJointWouldLeaveItsRange) {
  // Joint a starts 0.25 rad below its upper limit moving up at 0.9 rad/s: braking at amax stops
  // it 0.0475 rad short of the limit. Joint b's long move sets T, so a has time to spare, and
  // without position rows Ipopt has no reason to brake that hard.
  const MotionLimits L = uniform_limits(2, 1.0, 2.0);
  TimeOptimalMotion motion(L);
  const MotionInput in{JointVector{{9.75, 0.0}}, JointVector{{0.9, 0.0}}, JointVector{{9.0, 8.0}},
                       {}};
  MotionOutput out;
  ASSERT_EQ(motion.solve(in, &out), MotionResult::kOk) << out.message;
  EXPECT_EQ(out.solves, 2);
  EXPECT_TRUE(out.limits.ok) << out.limits.violation;
  EXPECT_GE(out.limits.position_margin, 0.0);
  expect_within_limits_densely(L, out.trajectory);
  expect_reaches(out.trajectory, in.qf, JointVector::Zero(2));
  EXPECT_GE(out.duration_s, out.analytic_s * (1.0 - 1e-7));
}

MotionLimits with_jerk(const MotionLimits& L, double jerk_over_acceleration) {
  return L.WithJerk(jerk_over_acceleration * L.acceleration());
}

TEST(TimeOptimalMotion, JerkLimitsHoldEverywhereWithContinuousAcceleration) {
  const MotionLimits L = with_jerk(motion_limits(), 4.0);
  TimeOptimalMotion motion(L);
  std::mt19937_64 rng(25);
  for (int c = 0; c < 10; ++c) {
    const MotionInput in{random_q(rng), {}, random_q(rng), {}};
    MotionOutput out;
    ASSERT_EQ(motion.solve(in, &out), MotionResult::kOk) << "case " << c << ": " << out.message;
    EXPECT_TRUE(out.limits.ok) << out.limits.violation;
    expect_within_limits_densely(L, out.trajectory);
    expect_reaches(out.trajectory, in.qf, JointVector::Zero(L.dof()));
    // A jerk limit costs time: never faster than the jerk-free optimum.
    EXPECT_GT(out.duration_s, out.analytic_s) << "case " << c;
    // Independently of the trajectory's own jerks: acceleration differences over dense samples,
    // which also catch a jump at a knot.
    const int n = L.dof();
    JointVector a(n), a_prev(n);
    constexpr int kSamples = 4000;
    const double dt = out.duration_s / kSamples;
    out.trajectory.sample(0.0, nullptr, nullptr, a_prev.data());
    EXPECT_LT(a_prev.cwiseAbs().maxCoeff(), 1e-9);
    for (int k = 1; k <= kSamples; ++k) {
      out.trajectory.sample(std::min(k * dt, out.duration_s * (1.0 - 1e-12)), nullptr, nullptr,
                            a.data());
      for (int i = 0; i < n; ++i) {
        ASSERT_LE(std::abs(a[i] - a_prev[i]), L.jerk()[i] * dt * (1.0 + 1e-6) + 1e-9)
            << "case " << c << " joint " << i << " t " << k * dt;
      }
      a_prev = a;
    }
    EXPECT_LT(a.cwiseAbs().maxCoeff(), L.jerk().maxCoeff() * dt * 2.0);  // back to zero at T
  }
}

TEST(TimeOptimalMotion, JerkLimitedLongMoveMatchesTheClosedForm) {
  // One joint, vmax 1, amax 2, jmax 8 (a²/j = 0.5 <= vmax: the acceleration reaches amax), from
  // rest to rest over 5 rad: jerk up, hold, down, cruise, and mirrored, T = Δ/v + v/a + a/j.
  const MotionLimits L = uniform_limits(1, 1.0, 2.0).WithJerk(JointVector::Constant(1, 8.0));
  const double T_exact = 5.0 / 1.0 + 1.0 / 2.0 + 2.0 / 8.0;
  for (const int segments : {16, 48}) {
    TimeOptimalOptions options;
    options.segments = segments;
    TimeOptimalMotion motion(L, options);
    MotionOutput out;
    ASSERT_EQ(motion.solve({JointVector::Zero(1), {}, JointVector::Constant(1, 5.0), {}}, &out),
              MotionResult::kOk) << out.message;
    // A discretisation of the exact problem (piecewise-linear accelerations on a uniform mesh):
    // never faster than its optimum, and closer on a finer mesh (measured: 3.2 % at 16
    // segments, 0.14 % at 48, 0.055 % at 96).
    EXPECT_GE(out.duration_s, T_exact * (1.0 - 1e-6));
    EXPECT_LT(out.duration_s, T_exact * (segments >= 48 ? 1.005 : 1.05));
    expect_within_limits_densely(L, out.trajectory);
  }
}

TEST(TimeOptimalMotion, RejectsJerkLimitsWithTheFullStateFormulation) {
  std::mt19937_64 rng(26);
  MotionOutput out;
  const MotionInput in{random_q(rng), {}, random_q(rng), {}};
  TimeOptimalOptions full_state;
  full_state.formulation = Formulation::kFullState;
  TimeOptimalMotion reference(with_jerk(motion_limits(), 4.0), full_state);
  EXPECT_EQ(reference.solve(in, &out), MotionResult::kInvalidInput);
  EXPECT_THAT(out.message, ::testing::HasSubstr("kCondensed"));
}


// Runs f with the working directory set to a fresh folder holding an ipopt.opt of the given text,
// on a new thread (the docking solver keeps one Ipopt application per thread: only a new one
// would read the file).
template <typename F>
void with_ipopt_opt(const std::string& text, F f) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dockplan_ipopt_opt_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "ipopt.opt") << text;
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  std::thread(f).join();
  std::filesystem::current_path(before);
  std::filesystem::remove_all(dir);
}

TEST(TimeOptimalMotion, AnIpoptOptFileInTheWorkingDirectoryChangesNothing) {
  std::mt19937_64 rng(23);
  const MotionInput in{random_q(rng), {}, random_q(rng), {}};
  MotionResult result = MotionResult::kInvalidInput;
  std::string message;
  with_ipopt_opt("max_iter 0\n", [&] {
    TimeOptimalMotion motion(motion_limits());
    MotionOutput out;
    result = motion.solve(in, &out);
    message = out.message;
  });
  EXPECT_EQ(result, MotionResult::kOk) << message;
}

TEST(TimeOptimalMotion, IpoptStatusIsNamedWhenItStops) {
  TimeOptimalOptions options;
  options.max_iterations = 1;
  TimeOptimalMotion motion(motion_limits(), options);
  std::mt19937_64 rng(24);
  const MotionInput in{random_q(rng), {}, random_q(rng), {}};
  MotionOutput out;
  ASSERT_EQ(motion.solve(in, &out), MotionResult::kSolverFailed);
  EXPECT_THAT(out.message, ::testing::HasSubstr("Maximum_Iterations_Exceeded (status -1)"));
}

}  // namespace
}  // namespace dockplan::solver
