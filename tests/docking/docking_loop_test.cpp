// The kinematic loop: ideal actuators (the joint state equals the last setpoint), the reference
// arm, a real analysis, a simulated vehicle streaming DVL-INS-like states at 10 Hz; no DDS.

#include "dockplan/planner/docking/docking_controller.hpp"

#include <cmath>
#include <cstdlib>
#include <atomic>
#include <chrono>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <iostream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "dockplan/planner/docking/path_prediction.hpp"
#include "servo_fixture.hpp"

namespace dockplan::planner::docking {
namespace {

using testing::reference_point;
using testing::servo_analysis;
using testing::servo_chain;
using testing::servo_direction;
using testing::servo_nominal;
using testing::SimulatedVehicle;

constexpr double kDt = 0.01;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A start configuration 0.3 rad away from the nominal pose in two joints: PREPARATION has work.
solver::JointVector home_q() {
  const planner::NominalDockingPose nominal = servo_nominal();
  solver::JointVector q = solver::JointVector::Map(nominal.q.data(), 5);
  q[1] += 0.3;
  q[2] -= 0.3;
  return q;
}

double metric_at(double u_m, double v_m) {
  return assess_grid_path(servo_analysis().directions[0], u_m, v_m).metric_mps;
}

// Simulated time runs faster than the worker thread: let it finish, as a simulator would.
void wait_for_preparation(const DockingController& controller) {
  while (controller.preparation_solving()) std::this_thread::yield();
}

struct LoopRecord {
  Phase final_phase = Phase::kIdle;
  double servo_start_s = kInf;
  double fallback_s = kInf;
  std::string fallback_reason;
  double docked_s = kInf;
  double max_tracking_error_before_fallback_m = 0.0;
  double last_state_stamp_s = -kInf;
  Phase phase_before_fallback = Phase::kIdle;
  int limit_violations = 0;  // setpoints beyond a position, velocity or acceleration limit
  double jumped_s = kInf;
  // At the first DOCKING tick: the TCP against the vehicle's true grasp point, m.
  double capture_error_m = kInf;
  double capture_lateral_error_m = kInf;  // its part in the projection plane
  double mean_tracking_error_m = 0.0;     // over the SERVOING ticks, against the prediction
  // At the probe tick (Scenario::probe_after_servo_s into SERVOING): the TCP's and the vehicle's
  // offsets along h, the controller's along-path distance to the grasp point and the true one
  // (the TCP's along-path position less the vehicle's), m.
  double probe_s = kInf;
  double probe_tcp_u_m = kInf, probe_vehicle_u_m = kInf;
  double probe_distance_m = kInf, probe_true_distance_m = kInf;
};

// How the vehicle drifts: from the moment SERVOING starts, or once it is within a distance of the
// grasp point.
struct Scenario {
  SimulatedVehicle vehicle;
  double drift_rate_mps = 0.0;
  double drift_within_m = kInf;  // start drifting this far before the grasp point (kInf: at once)
  double silent_after_servo_s = kInf;  // the vehicle's states stop this long into SERVOING
  double duration_s = 20.0;
  // Noisy navigation: DVL-INS states with 1 cm / 1 cm/s noise, plus 1 Hz USBL fixes 0.1 m noisy,
  // 0.3 s late, one in three an outlier 2 m off.
  bool noisy = false;
  // Only 1 Hz USBL fixes (no DVL-INS): 5 cm noise, 0.3 s late, no velocity.
  bool usbl_only = false;
  double usbl_noise_m = 0.05;   // per axis, 1σ
  double usbl_bearing_deg = 0.0;  // 1σ of each bearing angle, seen from the DS origin
  int usbl_outlier_every = 0;   // every n-th fix 2 m off (0: none)
  unsigned seed = 5;            // of the navigation noise
  double start_at_s = 0.0;  // when the operator sends START
  bool arm_stalls_in_servoing = false;  // the joint states stop following the setpoints
  double dt_s = kDt;  // the tick period (the controller's rate_hz must match)
  double jump_m = 0.0;  // the vehicle's path jumps sideways (along h) by this ...
  double jump_after_servo_s = kInf;  // ... this long into SERVOING
  double state_latency_s = 0.0;  // the DVL-INS states arrive this late (stamped when measured)
  double probe_after_servo_s = kInf;  // LoopRecord's probe, this long into SERVOING
};

LoopRecord run_loop(DockingController& controller, Scenario scenario) {
  LoopRecord record;
  SimulatedVehicle& vehicle = scenario.vehicle;
  const double s_grasp = servo_nominal().s_m;
  const solver::MotionLimits limits = solver::MotionLimits::FromChain(servo_chain());
  solver::JointVector qd_prev = solver::JointVector::Zero(5);
  JointStateSample joints;
  joints.q = home_q();
  joints.qd = solver::JointVector::Zero(5);
  joints.stamp_s = 0.0;
  EXPECT_TRUE(controller.offer_joint_state(joints, 0.0));
  bool started = false;
  bool drifting = false;
  std::mt19937_64 rng(scenario.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto noise3 = [&](double sigma) {
    return Eigen::Vector3d(sigma * gauss(rng), sigma * gauss(rng), sigma * gauss(rng));
  };
  int usbl_fixes = 0;
  int servo_ticks = 0;
  double tracking_sum = 0.0;
  const double dt = scenario.dt_s;
  const int per_state = static_cast<int>(std::lround(0.1 / dt));  // 10 Hz navigation
  for (int k = 0; k * dt <= scenario.duration_s; ++k) {
    const double now = k * dt;
    const bool silent = now >= record.servo_start_s + scenario.silent_after_servo_s;
    if (record.jumped_s == kInf && now >= record.servo_start_s + scenario.jump_after_servo_s) {
      vehicle.u0_m += scenario.jump_m;
      record.jumped_s = now;
    }
    if (!drifting && now >= record.servo_start_s &&
        s_grasp - (vehicle.s0_m + vehicle.approach_speed_mps * now) <= scenario.drift_within_m) {
      drifting = true;
      // Continue from where it is: same offset now, drifting from here on.
      vehicle.drift_from_s = now;
      vehicle.u_rate_mps = scenario.drift_rate_mps;
    }
    if (scenario.usbl_only && k % (10 * per_state) == 0 && !silent && now >= 0.3) {
      VehicleStateSample fix = vehicle.sample(now - 0.3);
      fix.source = "usbl";
      fix.has_velocity = false;
      // Bearing noise: perpendicular to the line of sight, growing with range.
      const double range = fix.p_DV.norm();
      const double bearing = scenario.usbl_bearing_deg * std::numbers::pi / 180.0;
      const Eigen::Vector3d los = fix.p_DV / range;
      const Eigen::Vector3d n1 = los.cross(Eigen::Vector3d::UnitZ()).normalized();
      const Eigen::Vector3d n2 = los.cross(n1);
      const double sigma = std::hypot(scenario.usbl_noise_m, range * bearing);
      for (int i = 0; i < 3; ++i) fix.covariance[static_cast<std::size_t>(i * 7)] = sigma * sigma;
      fix.p_DV += noise3(scenario.usbl_noise_m) +
                  range * bearing * (gauss(rng) * n1 + gauss(rng) * n2);
      if (scenario.usbl_outlier_every > 0 && ++usbl_fixes % scenario.usbl_outlier_every == 0) {
        fix.p_DV.y() += 2.0;
      }
      EXPECT_TRUE(controller.offer_vehicle_state(fix, now).accepted());
      record.last_state_stamp_s = now - 0.3;
    }
    if (!scenario.usbl_only && k % per_state == 0 && !silent && now >= scenario.state_latency_s) {
      VehicleStateSample sample = vehicle.sample(now - scenario.state_latency_s);
      if (scenario.noisy) {
        sample.p_DV += noise3(0.01);
        sample.v_DV_mps += noise3(0.01);
      }
      const IntakeResult r = controller.offer_vehicle_state(sample, now);
      EXPECT_TRUE(r.accepted()) << r.message;
      record.last_state_stamp_s = now - scenario.state_latency_s;
    }
    if (scenario.noisy && k % (10 * per_state) == 3 * per_state && !silent) {
      VehicleStateSample fix = vehicle.sample(now - 0.3);
      fix.source = "usbl";
      fix.has_velocity = false;
      for (int i = 0; i < 3; ++i) fix.covariance[static_cast<std::size_t>(i * 7)] = 0.1 * 0.1;
      fix.p_DV += noise3(0.1);
      if (++usbl_fixes % 3 == 0) fix.p_DV.y() += 2.0;
      EXPECT_TRUE(controller.offer_vehicle_state(fix, now).accepted());
    }
    if (k > 0) {
      joints.stamp_s = now;
      EXPECT_TRUE(controller.offer_joint_state(joints, now));
    }
    if (!started && now >= scenario.start_at_s) {
      const CommandOutcome outcome = controller.start(servo_direction(), now);
      EXPECT_TRUE(outcome.accepted) << outcome.message;
      wait_for_preparation(controller);
      started = true;
    }
    Setpoint setpoint;
    const TickResult result = controller.tick(now, &setpoint);
    EXPECT_EQ(result.wrote_setpoint, started);
    if (!started) continue;
    // Simulated time runs faster than Ipopt: wait for a re-plan as for the preparation.
    while (controller.replan_solving()) std::this_thread::yield();
    for (int i = 0; i < 5; ++i) {
      const bool ok = setpoint.q[i] >= limits.lower()[i] && setpoint.q[i] <= limits.upper()[i] &&
                      std::abs(setpoint.qd[i]) <= limits.velocity()[i] * (1 + 1e-12) &&
                      std::abs(setpoint.qdd[i]) <= limits.acceleration()[i] * (1 + 1e-12) &&
                      std::abs(setpoint.qd[i] - qd_prev[i]) <=
                          limits.acceleration()[i] * dt * (1 + 1e-9);
      record.limit_violations += ok ? 0 : 1;
    }
    qd_prev = setpoint.qd;
    if (!(scenario.arm_stalls_in_servoing && now >= record.servo_start_s)) {
      joints.q = setpoint.q;
      joints.qd = setpoint.qd;
    }
    const StatusSnapshot status = controller.status();
    if (std::getenv("DOCKPLAN_TRACE") && k % 10 == 0) {
      std::cout << now << " " << to_string(result.phase) << " d " << status.distance_to_grasp_m
                << " e " << status.tracking_error_m << " lat " << status.lateral_speed_mps
                << " ttc " << status.time_to_capture_s << "\n";
    }
    if (result.phase == Phase::kServoing && record.servo_start_s == kInf) record.servo_start_s = now;
    if (result.phase == Phase::kServoing && record.probe_s == kInf &&
        now >= record.servo_start_s + scenario.probe_after_servo_s) {
      const solver::ApproachDirection d = servo_direction();
      const Eigen::Vector3d tcp = servo_chain().tip_pose(setpoint.q.data()).p_RT - reference_point();
      const Eigen::Vector3d vehicle_now = vehicle.position(now) - reference_point();
      record.probe_s = now;
      record.probe_tcp_u_m = d.h().dot(tcp);
      record.probe_vehicle_u_m = d.h().dot(vehicle_now);
      record.probe_distance_m = status.distance_to_grasp_m;
      record.probe_true_distance_m = d.d().dot(tcp) - d.d().dot(vehicle_now);
    }
    if (result.phase == Phase::kServoing) {
      ++servo_ticks;
      tracking_sum += status.tracking_error_m;
    }
    if (result.phase == Phase::kDocking && record.capture_error_m == kInf) {
      const Eigen::Vector3d off =
          servo_chain().tip_pose(setpoint.q.data()).p_RT - vehicle.position(now);
      const solver::ApproachDirection d = servo_direction();
      record.capture_error_m = off.norm();
      record.capture_lateral_error_m = std::hypot(d.h().dot(off), d.w().dot(off));
    }
    if (result.phase == Phase::kFallback && record.fallback_s == kInf) {
      record.fallback_s = now;
      record.fallback_reason = status.reason;
    }
    if (record.fallback_s == kInf && result.phase != Phase::kFallback) {
      record.phase_before_fallback = result.phase;
      record.max_tracking_error_before_fallback_m =
          std::max(record.max_tracking_error_before_fallback_m, status.tracking_error_m);
    }
    record.final_phase = result.phase;
    if (result.phase == Phase::kDocked) {
      record.docked_s = now;
      break;
    }
    if (result.phase == Phase::kFallback && now > record.fallback_s + 0.5) break;
  }
  std::cout << "servoing at " << record.servo_start_s << " s, fallback at " << record.fallback_s
            << " s (" << record.fallback_reason << "), docked at " << record.docked_s
            << " s; largest tracking error before fallback "
            << record.max_tracking_error_before_fallback_m << " m\n";
  EXPECT_EQ(record.limit_violations, 0);
  record.mean_tracking_error_m = servo_ticks > 0 ? tracking_sum / servo_ticks : 0.0;
  if (record.capture_error_m < kInf) {
    std::cout << "at capture the TCP is " << record.capture_error_m << " m from the true grasp "
              << "point (" << record.capture_lateral_error_m << " m sideways); mean tracking "
              << "error in SERVOING " << record.mean_tracking_error_m << " m\n";
  }
  return record;
}

// A vehicle 3 m before the grasp point of the optimal path, approaching at 0.5 m/s.
Scenario approach(double u0_m) {
  Scenario s;
  s.vehicle.u0_m = u0_m;
  s.vehicle.v0_m = 0.0;
  s.vehicle.s0_m = servo_nominal().s_m - 3.0;
  s.vehicle.approach_speed_mps = 0.5;
  s.vehicle.drift_from_s = kInf;
  return s;
}

TEST(DockingLoop, DocksAVehicleDriftingAtHalfTheMetric) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  Scenario s = approach(-0.1);
  s.drift_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  ASSERT_GT(s.drift_rate_mps, 0.05);
  const LoopRecord r = run_loop(controller, s);
  EXPECT_EQ(r.final_phase, Phase::kDocked) << "fell back at " << r.fallback_s << " s: "
                                           << r.fallback_reason;
  EXPECT_LT(r.servo_start_s, r.docked_s);
  const StatusSnapshot status = controller.status();
  EXPECT_EQ(status.rejected_samples, 0u);
  EXPECT_GE(status.changes, 4u);  // PREPARATION, SERVOING, DOCKING, DOCKED
}

// The vehicle's navigation jumps 0.2 m sideways 0.5 s into SERVOING (a real jump: every fix after
// it is beyond the gate, the filter restarts after three): the controller re-plans a time-optimal
// interception with Ipopt on its worker, picks the plan up and tracks it, and docks.
TEST(DockingLoop, ReplansAnInterceptionWhenTheVehicleJumpsAndDocks) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  Scenario s = approach(-0.1);
  s.drift_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  s.jump_m = -0.2;  // against the drift: the vehicle stays in Q
  s.jump_after_servo_s = 0.5;
  const LoopRecord r = run_loop(controller, s);
  const StatusSnapshot status = controller.status();
  std::cout << "re-plans requested " << status.replans_requested << ", picked up "
            << status.replans << ", dropped " << status.replans_dropped << " ("
            << status.last_replan_drop << "); cause: " << status.last_replan_cause << "\n";
  EXPECT_EQ(r.final_phase, Phase::kDocked) << "fell back at " << r.fallback_s << " s: "
                                           << r.fallback_reason;
  EXPECT_LT(r.jumped_s, r.docked_s);
  EXPECT_GE(status.replans_requested, 1u);
  EXPECT_GE(status.replans, 1u);
  EXPECT_EQ(status.last_replan_cause, "the filter restarted");
}

// A plan picked up later than replan_max_age_s is dropped as stale, counted with its reason; the
// online step docks meanwhile.
TEST(DockingLoop, DropsAStaleReplanWithItsReason) {
  ControllerOptions options;
  options.replan_max_age_s = 0.001;  // less than a tick: every plan arrives stale
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = approach(-0.1);
  s.drift_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  s.jump_m = -0.2;
  s.jump_after_servo_s = 0.5;
  const LoopRecord r = run_loop(controller, s);
  const StatusSnapshot status = controller.status();
  EXPECT_EQ(r.final_phase, Phase::kDocked) << r.fallback_reason;
  EXPECT_GE(status.replans_requested, 1u);
  EXPECT_EQ(status.replans, 0u);
  EXPECT_EQ(status.replans_dropped, status.replans_requested);
  EXPECT_NE(status.last_replan_drop.find("stale: picked up 0.010 s after its request"),
            std::string::npos)
      << status.last_replan_drop;
}

// The same jump with re-planning off: nothing is requested (the counters count what happens).
TEST(DockingLoop, NoReplanWhenDisabled) {
  ControllerOptions options;
  options.replan = false;
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = approach(-0.1);
  s.drift_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  s.jump_m = -0.2;  // against the drift: the vehicle stays in Q
  s.jump_after_servo_s = 0.5;
  run_loop(controller, s);
  EXPECT_EQ(controller.status().replans_requested, 0u);
  EXPECT_EQ(controller.status().replans, 0u);
}

TEST(DockingLoop, DocksAtOneKilohertz) {
  ControllerOptions options;
  options.rate_hz = 1000.0;
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = approach(-0.1);
  s.drift_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  s.dt_s = 0.001;
  const LoopRecord r = run_loop(controller, s);
  EXPECT_EQ(r.final_phase, Phase::kDocked) << "fell back at " << r.fallback_s << " s: "
                                           << r.fallback_reason;
}

TEST(DockingLoop, DocksWithNoisyNavigationLateFixesAndOutliers) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  Scenario s = approach(-0.1);
  s.drift_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  s.noisy = true;
  const LoopRecord r = run_loop(controller, s);
  EXPECT_EQ(r.final_phase, Phase::kDocked) << "fell back at " << r.fallback_s << " s: "
                                           << r.fallback_reason;
  EXPECT_GT(controller.status().gated_samples, 0u);
}

// Position-only 1 Hz fixes (5 cm, 0.3 s late) dock only when configured for them: the state
// timeout above the fix period plus its latency, process noise for a slowly changing current, and
// a tracking bound and capture tolerance that cover the prediction's jump at each fix (velocity
// error ~0.03 m/s times 2-4 s to capture: 0.1-0.25 m; measured with the defaults this falls back
// on the tracking error, and a current setting in during SERVOING is not caught at all).
TEST(DockingLoop, DocksOnOneHertzUsblFixesAlone) {
  ControllerOptions options;  // the state timeout at its default: derived from the fixes' rate
  options.estimator.acceleration_psd = 0.001;
  options.tracking_error_bound_m = 0.3;
  options.capture_range_m = 0.1;
  options.capture_tolerance_m = 0.05;
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  // A steady current the filter has seen for 10 fixes before START.
  Scenario s = approach(-0.1);
  s.start_at_s = 10.0;
  s.vehicle.s0_m -= 0.5 * s.start_at_s;
  s.vehicle.u0_m = -0.1 - 0.5 * metric_at(-0.1, 0.0) * (s.start_at_s + 1.0);
  s.vehicle.drift_from_s = 0.0;
  s.vehicle.u_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  s.drift_within_m = -kInf;  // drifting all along, not from SERVOING on
  s.usbl_only = true;
  s.duration_s = 30.0;
  const LoopRecord r = run_loop(controller, s);
  (void)r.docked_s;
  EXPECT_EQ(r.final_phase, Phase::kDocked) << "fell back at " << r.fallback_s << " s: "
                                           << r.fallback_reason;
}

// A steady current the filter has seen for 10 fixes before START, on position-only 1 Hz fixes.
Scenario usbl_drift() {
  Scenario s = approach(-0.1);
  s.start_at_s = 10.0;
  s.vehicle.s0_m -= 0.5 * s.start_at_s;
  s.vehicle.u0_m = -0.1 - 0.5 * metric_at(-0.1, 0.0) * (s.start_at_s + 1.0);
  s.vehicle.drift_from_s = 0.0;
  s.vehicle.u_rate_mps = 0.5 * metric_at(-0.1, 0.0);
  s.drift_within_m = -kInf;  // drifting all along, not from SERVOING on
  s.usbl_only = true;
  s.duration_s = 30.0;
  return s;
}

// 1 Hz USBL alone (5 cm and 0.2° noise, 0.3 s late, every fifth fix an outlier 2 m off) with the
// defaults but for the state timeout, over 20 noise seeds: blending each fix's innovation over
// the fix period and extrapolating the drift only as far as it is known make the controller
// dock in some of them, where without both it docks in none. The true capture error (TCP to the
// vehicle's real grasp point when DOCKING begins) shows how far this is from a reliable catch:
// measured 9/20 docked, 2/20 within 0.1 m of the true grasp point (the filter's own belief is
// 0.15-0.3 m off in the others); with acceleration_psd 0.001 13/20 and 5/20.
TEST(DockingLoop, OneHertzUsblWithOnlyTheStateTimeoutRaisedDocksSometimes) {
  const auto count = [](const ControllerOptions& options, int* docked, int* caught) {
    *docked = *caught = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
      Scenario s = usbl_drift();
      s.usbl_bearing_deg = 0.2;
      s.usbl_outlier_every = 5;
      s.seed = seed;
      const LoopRecord r = run_loop(controller, s);
      if (r.final_phase == Phase::kDocked) ++*docked;
      if (r.final_phase == Phase::kDocked && r.capture_error_m < 0.1) ++*caught;
    }
  };
  ControllerOptions options;
  options.state_timeout_s = 1.5;
  int docked = 0, caught = 0;
  count(options, &docked, &caught);
  options.innovation_blend_s = 0.0;
  options.max_drift_std_m = 0.0;
  int docked_raw = 0, caught_raw = 0;
  count(options, &docked_raw, &caught_raw);
  std::cout << "1 Hz USBL over 20 seeds: docked " << docked << " (" << caught
            << " within 0.1 m of the true grasp point); without blending and the drift bound "
            << docked_raw << " (" << caught_raw << ")\n";
  EXPECT_GE(docked, 6);
  EXPECT_GT(docked, docked_raw);
  EXPECT_GE(caught, 1);
}

// Without the blend (innovation_blend_s = 0) the same vehicle's predicted path jumps at each fix:
// the arm's tracking error against it is larger on average.
TEST(DockingLoop, BlendingTheInnovationSmoothsTheTrackingOfOneHertzFixes) {
  ControllerOptions options;
  options.tracking_error_bound_m = 1.0;  // measure, do not fall back
  options.capture_tolerance_m = 1e-6;    // and do not dock: servo the whole approach
  Scenario s = usbl_drift();
  s.duration_s = 15.0;
  DockingController blended(servo_chain(), servo_analysis(), nullptr, options);
  const LoopRecord with_blend = run_loop(blended, s);
  options.innovation_blend_s = 0.0;
  DockingController raw(servo_chain(), servo_analysis(), nullptr, options);
  const LoopRecord without = run_loop(raw, s);
  std::cout << "mean tracking error: blended " << with_blend.mean_tracking_error_m << " m, raw "
            << without.mean_tracking_error_m << " m\n";
  // The default state timeout follows the 1 Hz fixes: both servo the whole approach.
  EXPECT_EQ(with_blend.fallback_s, kInf) << with_blend.fallback_reason;
  EXPECT_EQ(without.fallback_s, kInf) << without.fallback_reason;
  EXPECT_LT(with_blend.mean_tracking_error_m, without.mean_tracking_error_m);
}

// Position-only prediction (the paper's servoing) puts the arm on the path the vehicle is on now;
// the velocity-based prediction (the default) on the path it will be on at capture. A vehicle
// drifting at a third of the metric all along (the filter knows the drift before SERVOING),
// probed 2 s into SERVOING: the two differ by the drift over the time still to go.
TEST(DockingLoop, PositionOnlyPredictionServoesOnTheCurrentPathVelocityOnTheCaptureOne) {
  Scenario s = approach(-0.1);
  const double rate = metric_at(-0.1, 0.0) / 3.0;
  s.vehicle.drift_from_s = 0.0;
  s.vehicle.u_rate_mps = rate;
  s.vehicle.u0_m = -0.1 - 4.0 * rate;  // crosses -0.1 m 4 s after the start
  s.drift_within_m = -kInf;            // drifting all along, not from SERVOING on
  s.probe_after_servo_s = 2.0;
  const auto run = [&s](PredictionModel model) {
    ControllerOptions options;
    options.prediction = model;
    // The estimator told what this noiseless vehicle is (as the lab simulator tells it its sensor
    // and vehicle): with the defaults' 5 cm/s velocity noise and agile-current process noise the
    // drift would be extrapolated only ~1 s ahead (max_drift_std_m), not to capture.
    options.estimator.velocity_std_mps = 0.01;
    options.estimator.acceleration_psd = 1e-4;
    // Position-only as the paper-like set-up runs it: its target moves with the vehicle, which the
    // prediction filter would lag by its time constant.
    if (model == PredictionModel::kPositionOnly) options.prediction_filter_s = 0.0;
    DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
    const LoopRecord r = run_loop(controller, s);
    EXPECT_EQ(r.final_phase, Phase::kDocked) << r.fallback_reason;
    EXPECT_LT(r.probe_s, r.docked_s);
    return r;
  };
  const LoopRecord velocity = run(PredictionModel::kVelocity);
  const LoopRecord position = run(PredictionModel::kPositionOnly);
  const double u_at_capture = s.vehicle.u(velocity.docked_s);
  const double drift_to_go = rate * (velocity.docked_s - velocity.probe_s);
  std::cout << "probe: TCP u " << velocity.probe_tcp_u_m << " m (velocity), " << position.probe_tcp_u_m
            << " m (position-only); vehicle u " << velocity.probe_vehicle_u_m << " m now, "
            << u_at_capture << " m at capture\n";
  ASSERT_GT(drift_to_go, 0.06);
  EXPECT_NEAR(velocity.probe_tcp_u_m, u_at_capture, 0.25 * drift_to_go);
  EXPECT_NEAR(position.probe_tcp_u_m, position.probe_vehicle_u_m, 0.25 * drift_to_go);
  // The position-only arm follows the vehicle: it docks, but only by catching up at the end.
  EXPECT_GT(std::abs(position.probe_tcp_u_m - u_at_capture), 0.75 * drift_to_go);
}

// Vehicle states 0.3 s late: with delay compensation (the default) the controller's distance to
// the grasp point is the true one; without it the vehicle is where it was measured, 0.3-0.4 s of
// approach (at 0.5 m/s) farther away.
TEST(DockingLoop, WithoutDelayCompensationTheVehicleIsWhereItWasLastMeasured) {
  const auto run = [](bool compensate) {
    ControllerOptions options;
    options.delay_compensation = compensate;
    options.prediction = PredictionModel::kPositionOnly;
    DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
    Scenario s = approach(-0.1);
    s.state_latency_s = 0.3;
    s.probe_after_servo_s = 1.0;
    const LoopRecord r = run_loop(controller, s);
    EXPECT_EQ(r.final_phase, Phase::kDocked) << r.fallback_reason;
    return r;
  };
  const LoopRecord on = run(true);
  const LoopRecord off = run(false);
  std::cout << "distance to grasp: true " << on.probe_true_distance_m << " m, compensated "
            << on.probe_distance_m << " m; true " << off.probe_true_distance_m
            << " m, uncompensated " << off.probe_distance_m << " m\n";
  EXPECT_NEAR(on.probe_distance_m, on.probe_true_distance_m, 0.03);
  EXPECT_GT(off.probe_distance_m - off.probe_true_distance_m, 0.5 * 0.3 - 0.03);
  EXPECT_LT(off.probe_distance_m - off.probe_true_distance_m, 0.5 * 0.4 + 0.03);
}

// The prediction filter removes the fix-to-fix noise of a velocity-based prediction seconds
// ahead: on noisy navigation (DVL-INS 1 cm, 1 cm/s; 1 Hz USBL fixes with outliers) the arm's
// tracking error against the prediction is smaller on average with it, and it still docks.
TEST(DockingLoop, ThePredictionFilterSmoothsTheTrackingOfNoisyNavigation) {
  const auto run = [](double filter_s) {
    ControllerOptions options;
    options.prediction_filter_s = filter_s;
    DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
    Scenario s = approach(-0.1);
    s.drift_rate_mps = 0.5 * metric_at(-0.1, 0.0);
    s.noisy = true;
    const LoopRecord r = run_loop(controller, s);
    EXPECT_EQ(r.final_phase, Phase::kDocked) << r.fallback_reason;
    return r;
  };
  const LoopRecord filtered = run(ControllerOptions{}.prediction_filter_s);
  const LoopRecord raw = run(0.0);
  std::cout << "mean tracking error: filtered " << filtered.mean_tracking_error_m << " m, raw "
            << raw.mean_tracking_error_m << " m\n";
  ASSERT_GT(ControllerOptions{}.prediction_filter_s, 0.0);
  EXPECT_LT(filtered.mean_tracking_error_m, 0.8 * raw.mean_tracking_error_m);
}

// The staleness reason says when a source's own rate cannot meet a fixed timeout.
TEST(DockingLoop, StaleReasonNamesASourceTooSlowForTheTimeout) {
  ControllerOptions options;
  options.state_timeout_s = 0.5;
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = usbl_drift();
  const LoopRecord r = run_loop(controller, s);
  ASSERT_EQ(r.final_phase, Phase::kFallback);
  EXPECT_NE(r.fallback_reason.find("source 'usbl' arrives every 1.00 s, 0.30 s late: raise "
                                   "--state-timeout above its period + latency, 1.30 s"),
            std::string::npos)
      << r.fallback_reason;
}

TEST(DockingLoop, FallsBackOnLateralSpeedAtTwiceTheMetricBeforeTheTrackingErrorExceedsDth) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  Scenario s = approach(0.0);
  s.drift_rate_mps = 2.0 * metric_at(0.0, 0.0);
  s.drift_within_m = 0.5;  // a current sets in 1 s before capture
  const LoopRecord r = run_loop(controller, s);
  ASSERT_EQ(r.final_phase, Phase::kFallback);
  EXPECT_EQ(r.phase_before_fallback, Phase::kServoing);
  EXPECT_NE(r.fallback_reason.find("lateral speed exceeds m(P)"), std::string::npos)
      << r.fallback_reason;
  EXPECT_LT(r.max_tracking_error_before_fallback_m, servo_analysis().study.d_th_m);
}

TEST(DockingLoop, FallsBackOnLateralSpeedKnownBeforeServoing) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  Scenario s = approach(-0.3);
  s.vehicle.drift_from_s = 0.0;
  s.vehicle.u_rate_mps = 2.0 * metric_at(0.0, 0.0);
  const LoopRecord r = run_loop(controller, s);
  ASSERT_EQ(r.final_phase, Phase::kFallback);
  EXPECT_NE(r.fallback_reason.find("lateral speed exceeds m(P)"), std::string::npos)
      << r.fallback_reason;
  EXPECT_LE(r.fallback_s, r.servo_start_s + kDt);
}

// A hovering vehicle (time to capture at its bound, 10 s) drifting just below the allowed speed:
// its current path is in Q but the predicted one is out of the arm's reach.
TEST(DockingLoop, FallsBackWhenThePredictedPathHasNoDockingPose) {
  ControllerOptions options;
  options.max_drift_std_m = 0.0;  // extrapolate the drift over the whole (10 s) horizon
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = approach(-0.1);
  s.vehicle.approach_speed_mps = 0.0;
  s.vehicle.drift_from_s = 0.0;
  s.vehicle.u_rate_mps = 0.8 * metric_at(0.0, 0.0);
  s.drift_within_m = -kInf;
  const LoopRecord r = run_loop(controller, s);
  ASSERT_EQ(r.final_phase, Phase::kFallback);
  EXPECT_NE(r.fallback_reason.find("no docking pose on the predicted path"), std::string::npos)
      << r.fallback_reason;
}

// The arm stops following its setpoints (a stalled joint): the tracking error, measured from the
// joint states, grows past d_th once the vehicle drifts away, after the grace period.
TEST(DockingLoop, FallsBackWhenTheTrackingErrorExceedsItsBound) {
  ControllerOptions options;
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = approach(-0.2);
  s.vehicle.s0_m -= 3.0;  // 12 s to capture: time to drift
  s.drift_rate_mps = 0.5 * metric_at(0.0, 0.0);
  s.arm_stalls_in_servoing = true;
  const LoopRecord r = run_loop(controller, s);
  ASSERT_EQ(r.final_phase, Phase::kFallback);
  EXPECT_NE(r.fallback_reason.find("tracking error exceeds its bound"), std::string::npos)
      << r.fallback_reason;
  EXPECT_GE(r.fallback_s, r.servo_start_s + options.tracking_error_grace_s);
}

// 10 Hz states: the derived timeout is its floor, 0.5 s (2.5 periods + no latency is less).
TEST(DockingLoop, AVehicleWhoseStateStopsFallsBackWithinTheTimeoutPlusOneTick) {
  ControllerOptions options;
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = approach(0.0);
  s.silent_after_servo_s = 0.5;
  const LoopRecord r = run_loop(controller, s);
  ASSERT_EQ(r.final_phase, Phase::kFallback);
  EXPECT_NE(r.fallback_reason.find("vehicle state stale"), std::string::npos) << r.fallback_reason;
  const double timeout = controller.status().state_timeout_s;
  EXPECT_DOUBLE_EQ(timeout, options.state_timeout_min_s);
  EXPECT_LE(r.fallback_s, r.last_state_stamp_s + timeout + s.dt_s + 1e-9);
  EXPECT_GT(r.fallback_s, r.last_state_stamp_s + timeout - 1e-9);
}

// 1 Hz USBL fixes 0.3 s late, the controller at its defaults: the state timeout follows the
// source (2.5 periods + latency = 2.8 s), so the vehicle is servoed on between fixes, and when the
// fixes stop it falls back within that timeout plus one tick.
TEST(DockingLoop, AOneHertzSourceServoesOnTheDefaultTimeoutAndFallsBackWhenItStops) {
  ControllerOptions options;
  options.tracking_error_bound_m = 1.0;  // judge the state timeout alone
  options.capture_tolerance_m = 1e-6;    // and do not dock: servo until the fixes stop
  DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
  Scenario s = usbl_drift();
  s.silent_after_servo_s = 3.0;
  const LoopRecord r = run_loop(controller, s);
  ASSERT_EQ(r.final_phase, Phase::kFallback);
  EXPECT_NE(r.fallback_reason.find("vehicle state stale"), std::string::npos) << r.fallback_reason;
  EXPECT_NE(r.fallback_reason.find("source 'usbl', every 1.00 s, + 0.30 s latency"), std::string::npos)
      << r.fallback_reason;
  const double timeout = controller.status().state_timeout_s;
  EXPECT_NEAR(timeout, 2.5 * 1.0 + 0.3, 1e-9);
  // Servoing lasted until the fixes stopped and the timeout ran out: no fallback in between.
  EXPECT_GE(r.fallback_s, r.servo_start_s + s.silent_after_servo_s);
  EXPECT_LE(r.fallback_s, r.last_state_stamp_s + timeout + s.dt_s + 1e-9);
  EXPECT_GT(r.fallback_s, r.last_state_stamp_s + timeout - 1e-9);
}

TEST(DockingLoop, AbortHoldsThenRetreatsToTheNominalPoseWithinLimits) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  const solver::MotionLimits limits = solver::MotionLimits::FromChain(servo_chain());
  JointStateSample joints;
  joints.q = home_q();
  joints.stamp_s = 0.0;
  ASSERT_TRUE(controller.offer_joint_state(joints, 0.0));
  ASSERT_TRUE(controller.start(servo_direction(), 0.0).accepted);
  wait_for_preparation(controller);
  Setpoint sp;
  for (int k = 0; k < 30; ++k) {  // mid-preparation, moving
    controller.tick(k * kDt, &sp);
    joints.q = sp.q;
    joints.stamp_s = (k + 1) * kDt;
    controller.offer_joint_state(joints, joints.stamp_s);
  }
  ASSERT_GT(sp.qd.cwiseAbs().maxCoeff(), 0.01);
  const CommandOutcome aborted = controller.abort(0.3);
  EXPECT_TRUE(aborted.accepted);
  EXPECT_EQ(aborted.phase, Phase::kFallback);
  solver::JointVector v_prev = sp.qd;
  for (int k = 30; k < 1000; ++k) {
    controller.tick(k * kDt, &sp);
    for (int i = 0; i < 5; ++i) {
      ASSERT_LE(std::abs(sp.qd[i]), limits.velocity()[i] * (1 + 1e-12));
      ASSERT_LE(std::abs(sp.qd[i] - v_prev[i]), limits.acceleration()[i] * kDt * (1 + 1e-9));
    }
    v_prev = sp.qd;
    joints.q = sp.q;
    joints.stamp_s = (k + 1) * kDt;
    controller.offer_joint_state(joints, joints.stamp_s);
  }
  const planner::NominalDockingPose nominal = servo_nominal();
  EXPECT_LT((sp.q - solver::JointVector::Map(nominal.q.data(), 5)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(controller.reset(10.0).phase, Phase::kIdle);
}

TEST(DockingLoop, StartRefusesAnUncoveredDirectionAndAStartWithoutJointStates) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  const CommandOutcome no_joints = controller.start(servo_direction(), 0.0);
  EXPECT_FALSE(no_joints.accepted);
  EXPECT_NE(no_joints.message.find("refused: START before any joint state"), std::string::npos)
      << no_joints.message;
  JointStateSample joints;
  joints.q = home_q();
  ASSERT_TRUE(controller.offer_joint_state(joints, 0.0));
  const CommandOutcome sideways =
      controller.start(solver::ApproachDirection::FromDegrees(90.0, 0.0), 0.0);
  EXPECT_FALSE(sideways.accepted);
  EXPECT_EQ(sideways.phase, Phase::kIdle);
  EXPECT_NE(sideways.message.find("refused: START for heading 90.000 deg"), std::string::npos)
      << sideways.message;
  EXPECT_TRUE(controller.start(servo_direction(), 0.0).accepted);
  const CommandOutcome again = controller.start(servo_direction(), 0.0);
  EXPECT_FALSE(again.accepted);
  EXPECT_EQ(again.message, "refused: START while PREPARATION: a docking is in progress (ABORT first)");
}

// With a clearance model the preparation motion is Ipopt's, solved on the worker while the tick
// holds the arm where it is (wall time passes: ticks are paced at 1 ms of real time here).
TEST(DockingLoop, PreparationWithClearanceIsSolvedOnTheWorkerWhileTheTickHolds) {
  const std::string urdf = std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf";
  const solver::ClearanceModel clearance = solver::ClearanceModel::Load(servo_chain(), urdf);
  ControllerOptions options;
  options.preparation.predefined_waypoints = solver::read_predefined_waypoints(
      solver::default_preparation_file(urdf), servo_chain());
  DockingController controller(servo_chain(), servo_analysis(), &clearance, options);
  const double deg = std::numbers::pi / 180.0;
  JointStateSample joints;
  joints.q = solver::JointVector(5);
  joints.q << 0.0, 80.0 * deg, -150.0 * deg, 0.0, 0.0;  // home: stowed against the DS
  const solver::JointVector home = joints.q;
  ASSERT_TRUE(controller.offer_joint_state(joints, 0.0));
  ASSERT_TRUE(controller.start(servo_direction(), 0.0).accepted);
  SimulatedVehicle hovering;
  hovering.s0_m = servo_nominal().s_m - 3.0;
  hovering.approach_speed_mps = 0.0;
  hovering.drift_from_s = kInf;
  int held_ticks = 0;
  bool servoing = false;
  double least_clearance = kInf;
  for (int k = 0; k < 20000 && !servoing; ++k) {
    const double now = k * kDt;
    if (k % 10 == 0) controller.offer_vehicle_state(hovering.sample(now), now);
    if (k > 0) {
      joints.stamp_s = now;
      controller.offer_joint_state(joints, now);
    }
    const bool solving = controller.preparation_solving();
    Setpoint sp;
    const TickResult r = controller.tick(now, &sp);
    ASSERT_NE(r.phase, Phase::kFallback) << controller.status().reason;
    if (solving) {
      ++held_ticks;
      ASSERT_LT((sp.q - home).cwiseAbs().maxCoeff(), 1e-12);
      // Pace simulated time to wall time while Ipopt runs, as a service's clock would.
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    least_clearance = std::min(least_clearance, clearance.min_clearance(sp.q.data()));
    joints.q = sp.q;
    joints.qd = sp.qd;
    servoing = r.phase == Phase::kServoing;
  }
  EXPECT_TRUE(servoing) << controller.status().reason;
  std::cout << held_ticks << " ticks held while the worker solved; least clearance of the "
            << "commanded motion " << least_clearance << " m\n";
  EXPECT_GT(held_ticks, 0);
  // The online step follows the plan within a tick of lag; the plan keeps 2 cm.
  EXPECT_GT(least_clearance, solver::kDefaultClearanceM - 0.005);
}

// The threads of a service: two listeners offering vehicle and joint states, an operator sending
// commands, the control thread ticking, a status reader; on the wall clock for 1.5 s. Every
// setpoint keeps the limits and seq increases (run it under -fsanitize=thread for races).
TEST(DockingLoop, ListenersCommandsAndTheTickRunConcurrently) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  const solver::MotionLimits limits = solver::MotionLimits::FromChain(servo_chain());
  const auto t0 = std::chrono::steady_clock::now();
  const auto clock = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::atomic<bool> stop{false};
  std::mutex arm_mutex;
  JointStateSample arm;
  arm.q = home_q();
  arm.qd = solver::JointVector::Zero(5);
  SimulatedVehicle vehicle = approach(0.0).vehicle;
  std::thread vehicle_listener([&] {
    while (!stop) {
      const double now = clock();
      controller.offer_vehicle_state(vehicle.sample(now), now);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  std::thread joint_listener([&] {
    while (!stop) {
      JointStateSample js;
      {
        const std::lock_guard lock(arm_mutex);
        js = arm;
      }
      js.stamp_s = clock();
      controller.offer_joint_state(js, js.stamp_s);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  std::thread operator_thread([&] {
    int k = 0;
    while (!stop) {
      switch (k++ % 3) {
        case 0: controller.start(servo_direction(), clock()); break;
        case 1: controller.abort(clock()); break;
        default: controller.reset(clock()); break;
      }
      (void)controller.status();
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
    }
  });
  std::uint64_t last_seq = 0;
  int setpoints = 0;
  while (clock() < 1.5) {
    Setpoint sp;
    const TickResult r = controller.tick(clock(), &sp);
    if (r.wrote_setpoint) {
      ++setpoints;
      ASSERT_GT(sp.seq, last_seq);
      last_seq = sp.seq;
      for (int i = 0; i < 5; ++i) {
        ASSERT_TRUE(std::isfinite(sp.q[i]) && std::isfinite(sp.qd[i]) && std::isfinite(sp.qdd[i]));
        ASSERT_GE(sp.q[i], limits.lower()[i]);
        ASSERT_LE(sp.q[i], limits.upper()[i]);
        ASSERT_LE(std::abs(sp.qd[i]), limits.velocity()[i] * (1 + 1e-12));
        ASSERT_LE(std::abs(sp.qdd[i]), limits.acceleration()[i] * (1 + 1e-12));
      }
      const std::lock_guard lock(arm_mutex);
      arm.q = sp.q;
      arm.qd = sp.qd;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  stop = true;
  vehicle_listener.join();
  joint_listener.join();
  operator_thread.join();
  EXPECT_GT(setpoints, 100);
  EXPECT_GE(controller.status().changes, 3u);
}

// The lateral-speed check must use the metric under the arm's acceleration limits: an analysis of
// the infinite-acceleration metric is re-scored at construction, to what an acceleration-aware
// analysis of the same poses says.
TEST(DockingController, RescoresAnInfiniteAccelerationAnalysis) {
  planner::Study study = servo_analysis().study;
  study.acceleration_aware = false;
  planner::AnalysisOptions analysis_options;
  analysis_options.threads = 1;
  const planner::Analysis paper = planner::analyze(servo_chain(), nullptr, study, analysis_options);
  const DockingController controller(servo_chain(), paper, nullptr, {});
  EXPECT_TRUE(controller.analysis().study.acceleration_aware);
  const auto& rescored = controller.analysis().directions[0].metric_mps;
  const auto& aware = servo_analysis().directions[0].metric_mps;
  const auto& infinite = paper.directions[0].metric_mps;
  ASSERT_EQ(rescored.size(), aware.size());
  double largest_difference = 0.0;
  for (std::size_t k = 0; k < aware.size(); ++k) {
    EXPECT_NEAR(rescored[k], aware[k], 1e-12) << "path " << k;
    largest_difference = std::max(largest_difference, infinite[k] - aware[k]);
  }
  EXPECT_GT(largest_difference, 0.01);  // the paper's metric promises more than the arm can do
}

TEST(DockingController, RejectsBadOptionsByName) {
  const auto message = [](ControllerOptions options) {
    try {
      DockingController controller(servo_chain(), servo_analysis(), nullptr, options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ControllerOptions o;
  o.rate_hz = 0.0;
  EXPECT_EQ(message(o), "ControllerOptions::rate_hz = 0: must be finite and > 0");
  o = {};
  o.lateral_speed_margin = 1.5;
  EXPECT_EQ(message(o), "ControllerOptions::lateral_speed_margin = 1.5: must be in [0, 1)");
  o = {};
  o.state_timeout_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message(o), "ControllerOptions::state_timeout_s = nan: must be finite and >= 0");
  o = {};
  o.state_timeout_max_s = 0.2;
  EXPECT_EQ(message(o),
            "ControllerOptions::state_timeout_max_s = 0.2: must be finite and >= state_timeout_min_s");
  o = {};
  o.prediction_filter_s = -0.5;
  EXPECT_EQ(message(o), "ControllerOptions::prediction_filter_s = -0.5: must be finite and >= 0");
  o = {};
  o.prediction = static_cast<PredictionModel>(7);
  EXPECT_EQ(message(o), "ControllerOptions::prediction = 7: must be kVelocity or kPositionOnly");
  o = {};
  o.estimator.gate_chi2 = -1.0;
  EXPECT_NE(message(o).find("gate_chi2"), std::string::npos);
}

TEST(DockingLoop, NoSetpointBeforeTheFirstStart) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  Setpoint sp;
  sp.seq = 77;
  const TickResult r = controller.tick(0.0, &sp);
  EXPECT_FALSE(r.wrote_setpoint);
  EXPECT_EQ(sp.seq, 77u);
  EXPECT_EQ(r.phase, Phase::kIdle);
}

}  // namespace
}  // namespace dockplan::planner::docking
