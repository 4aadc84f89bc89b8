// The vehicle estimator against analytic answers: a vehicle on a known line with known drift,
// exact and noisy (1 Hz USBL-like fixes with latency, outliers and a dropout).

#include "dockplan/planner/docking/vehicle_estimator.hpp"

#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "dockplan/planner/docking/vehicle_state.hpp"

namespace dockplan::planner::docking {
namespace {

const Eigen::Vector3d kP0(3.0, 0.4, -0.2);
const Eigen::Vector3d kV(-0.5, 0.08, 0.01);

Eigen::Vector3d truth(double t) { return kP0 + kV * t; }

VehicleStateSample fix(double t, const Eigen::Vector3d& p, double std_m, bool with_velocity,
                       const Eigen::Vector3d& v = kV) {
  VehicleStateSample s;
  s.stamp_s = t;
  s.source = with_velocity ? "dvl-ins" : "usbl";
  s.p_DV = p;
  s.v_DV_mps = v;
  s.has_velocity = with_velocity;
  for (int k = 0; k < 3; ++k) s.covariance[static_cast<std::size_t>(k * 7)] = std_m * std_m;
  return s;
}

TEST(VehicleEstimator, ConvergesOnAKnownLineFromExactFixes) {
  VehicleEstimator estimator;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    estimator.update(fix(t, truth(t), 0.0, false), t);
  }
  const VehicleEstimate e = estimator.predict(12.0);
  ASSERT_TRUE(e.valid);
  EXPECT_LT((e.v_mps - kV).norm(), 2e-3);
  EXPECT_LT((e.p_m - truth(12.0)).norm(), 5e-3);
  EXPECT_EQ(estimator.gated(), 0u);
}

TEST(VehicleEstimator, UsesTheSourcesVelocity) {
  VehicleEstimator estimator;
  // One fix with velocity: the velocity is known at once (to its stated accuracy).
  estimator.update(fix(0.0, truth(0.0), 0.02, true), 0.0);
  EXPECT_LT((estimator.predict(0.0).v_mps - kV).norm(), 1e-12);
  const VehicleEstimate e = estimator.predict(2.0);
  EXPECT_LT((e.p_m - truth(2.0)).norm(), 1e-9);
}

// 1 Hz USBL-like fixes: 0.15 m noise per axis, 0.3 s latency, 10 % outliers 2-5 m off, a 5 s
// dropout; the estimate stays within bounds its own covariance explains. The process noise is
// tuned for a position-only source and a slowly changing current (0.001 m²/s³: ~0.03 m/s of drift
// change per second); the default suits 10 Hz DVL-INS states.
TEST(VehicleEstimator, NoisyOneHertzFixesWithLatencyOutliersAndDropouts) {
  EstimatorOptions options;
  options.acceleration_psd = 0.001;
  VehicleEstimator estimator(options);
  std::mt19937_64 rng(99);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int outliers = 0;
  double worst_velocity_error = 0.0, worst_position_error = 0.0;
  double sum_p2 = 0.0, sum_v2 = 0.0, raw_p2 = 0.0;
  int samples = 0, raw_samples = 0;
  for (int k = 0; k <= 60; ++k) {
    const double t = k;
    if (t >= 20.0 && t < 25.0) continue;  // dropout
    Eigen::Vector3d p = truth(t) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    if (k > 3 && unit(rng) < 0.1) {
      p += Eigen::Vector3d(2.0 + 3.0 * unit(rng), 0.0, 0.0);
      ++outliers;
    }
    if (k >= 15 && (p - truth(t)).norm() < 1.0) {
      raw_p2 += (p - truth(t)).squaredNorm();
      ++raw_samples;
    }
    estimator.update(fix(t, p, 0.15, false), t + 0.3);
    if (k >= 15) {
      const VehicleEstimate e = estimator.predict(t);
      const double ev = (e.v_mps - kV).norm();
      const double ep = (e.p_m - truth(t)).norm();
      worst_velocity_error = std::max(worst_velocity_error, ev);
      worst_position_error = std::max(worst_position_error, ep);
      sum_p2 += ep * ep;
      sum_v2 += ev * ev;
      ++samples;
      // 4 σ of the filter's own covariance (3-D: sqrt of the trace).
      EXPECT_LT(ep, 4.0 * std::sqrt(e.P_pp.trace()) + 1e-9) << "t = " << t;
      EXPECT_LT(ev, 4.0 * std::sqrt(e.P_vv.trace()) + 1e-9) << "t = " << t;
    }
  }
  const double rms_p = std::sqrt(sum_p2 / samples), rms_v = std::sqrt(sum_v2 / samples);
  const double raw_rms_p = std::sqrt(raw_p2 / raw_samples);
  std::cout << "position error rms " << rms_p << " m (raw fixes " << raw_rms_p << " m), worst "
            << worst_position_error << " m; velocity error rms " << rms_v << " m/s, worst "
            << worst_velocity_error << " m/s; " << outliers << " outliers, " << estimator.gated()
            << " gated\n";
  EXPECT_LT(rms_p, 0.8 * raw_rms_p);  // the filter is better than the fixes it is given
  EXPECT_LT(rms_v, 0.06);
  ASSERT_GT(outliers, 2);
  EXPECT_GE(estimator.gated(), static_cast<std::uint64_t>(outliers));
  EXPECT_EQ(estimator.restarts(), 0u);
  EXPECT_LT(worst_velocity_error, 0.15);
  EXPECT_LT(worst_position_error, 0.5);  // the worst is at the end of the 5 s dropout
  EXPECT_NEAR(estimator.predict(60.0).latency_s, 0.3, 1e-9);
}

TEST(VehicleEstimator, RestartsAfterAJumpTheGateKeepsRejecting) {
  EstimatorOptions options;
  options.restart_after_gated = 3;
  VehicleEstimator estimator(options);
  for (int k = 0; k <= 10; ++k) estimator.update(fix(k, truth(k), 0.05, false), k);
  const Eigen::Vector3d moved(0.0, 4.0, 0.0);
  EXPECT_EQ(estimator.update(fix(11, truth(11) + moved, 0.05, false), 11), EstimatorUpdate::kGated);
  EXPECT_EQ(estimator.update(fix(12, truth(12) + moved, 0.05, false), 12), EstimatorUpdate::kGated);
  EXPECT_EQ(estimator.update(fix(13, truth(13) + moved, 0.05, false), 13), EstimatorUpdate::kRestarted);
  EXPECT_LT((estimator.predict(13).p_m - (truth(13) + moved)).norm(), 1e-9);
  EXPECT_EQ(estimator.gated(), 2u + 1u);
}

TEST(VehicleEstimator, BringsALateSampleForwardAlongTheVelocity) {
  VehicleEstimator estimator;
  estimator.update(fix(0.0, truth(0.0), 0.02, true), 0.0);
  estimator.update(fix(1.0, truth(1.0), 0.02, true), 1.0);
  // A USBL fix stamped 0.6 s earlier than the filter's time, exact: it must not pull the
  // estimate back to where the vehicle was then.
  estimator.update(fix(0.4, truth(0.4), 0.02, false), 1.1);
  EXPECT_LT((estimator.predict(1.0).p_m - truth(1.0)).norm(), 1e-6);
  EXPECT_DOUBLE_EQ(estimator.stamp(), 1.0);
}

TEST(VehicleEstimator, RejectsBadOptions) {
  EstimatorOptions options;
  options.acceleration_psd = 0.0;
  EXPECT_THROW(VehicleEstimator{options}, std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::planner::docking
