// Property test of the controller's one promise that must hold whatever arrives: no setpoint
// beyond the position, velocity or acceleration limits, none with a NaN, sequence numbers strictly
// increasing. rapidcheck draws episodes of 500 ticks each: an action byte per tick (normal, NaN
// fields, position jumps, reordered and stale stamps, bad quaternions and covariances, missing or
// garbage joint states, repeated, backward, NaN and jumping clocks, random commands) and a seed for
// the values; 2000 episodes are 10^6 ticks.

#include "dockplan/planner/docking/docking_controller.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <rapidcheck.h>

#include "servo_fixture.hpp"

namespace dockplan::planner::docking {
namespace {

using testing::servo_analysis;
using testing::servo_chain;
using testing::servo_direction;
using testing::servo_nominal;
using testing::SimulatedVehicle;

constexpr int kTicksPerEpisode = 500;
constexpr int kEpisodes = 2000;
constexpr double kDt = 0.01;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Totals {
  long long ticks = 0;
  long long setpoints = 0;
  long long per_phase[7] = {};
};

// What can go wrong in one tick. The lower byte values are the garbage; most bytes are a normal
// tick, so episodes still reach SERVOING and DOCKING.
enum Action : int {
  kStart = 0, kAbort, kReset, kNanPosition, kNanQuaternion, kReorderedStamp, kJump, kBadQuaternion,
  kBadCovariance, kTooFast, kNoJointState, kNanJointState, kWrongSizeJointState, kOldJointState,
  kRepeatClock, kBackwardClock, kNanClock, kClockJump, kSilentVehicle, kNanFieldVelocity,
  kNormal
};

Action action_of(std::uint8_t byte) { return byte < kNormal * 3 ? Action(byte / 3) : kNormal; }

// One episode: returns false (with a message) at the first broken promise.
bool run_episode(const std::vector<std::uint8_t>& actions, std::uint64_t seed, Totals* totals,
                 std::string* failure) {
  const solver::MotionLimits L = solver::MotionLimits::FromChain(servo_chain());
  const int n = L.dof();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});

  const planner::NominalDockingPose nominal = servo_nominal();
  SimulatedVehicle vehicle;
  vehicle.u0_m = 0.3 * (2.0 * unit(rng) - 1.0);
  vehicle.v0_m = 0.3 * (2.0 * unit(rng) - 1.0);
  vehicle.s0_m = nominal.s_m - (0.3 + 2.0 * unit(rng));
  vehicle.approach_speed_mps = 0.2 + 0.6 * unit(rng);
  vehicle.u_rate_mps = 0.2 * (2.0 * unit(rng) - 1.0);
  vehicle.drift_from_s = 0.0;

  JointStateSample joints;
  joints.q = solver::JointVector::Map(nominal.q.data(), n);
  const double spread = unit(rng) < 0.3 ? 1.0 : 0.05;  // some episodes start far from nominal
  for (int i = 0; i < n; ++i) {
    joints.q[i] = std::clamp(joints.q[i] + spread * (2.0 * unit(rng) - 1.0), L.lower()[i], L.upper()[i]);
  }
  joints.qd = solver::JointVector::Zero(n);

  double now = 0.0, clock = 0.0, vehicle_stamp = -1.0;
  int silent_ticks = 0;
  std::uint64_t last_seq = 0;
  bool have_last = false;
  double last_now = 0.0;
  solver::JointVector last_qd = solver::JointVector::Zero(n);
  const auto fail = [&](const std::string& what) {
    *failure = what;
    return false;
  };
  for (int k = 0; k < kTicksPerEpisode; ++k) {
    const Action a = k == 2 ? kStart : action_of(actions[static_cast<std::size_t>(k)]);
    clock += kDt;
    now = clock;
    if (a == kRepeatClock) now = last_now;
    if (a == kBackwardClock) now = last_now - 0.05;
    if (a == kNanClock) now = kNaN;
    if (a == kClockJump) clock += 1.0, now = clock;
    if (a == kSilentVehicle) silent_ticks = 80;

    // The vehicle, 10 Hz, or garbage.
    if (silent_ticks > 0) --silent_ticks;
    if ((k % 10 == 0 && silent_ticks == 0) || (a >= kNanPosition && a <= kTooFast) ||
        a == kNanFieldVelocity) {
      VehicleStateSample s = vehicle.sample(clock);
      if (a == kNanPosition) s.p_DV.y() = kNaN;
      if (a == kNanQuaternion) s.q_DV.w() = kNaN;
      if (a == kNanFieldVelocity) s.v_DV_mps.z() = std::numeric_limits<double>::infinity();
      if (a == kReorderedStamp) s.stamp_s = vehicle_stamp - 0.3 * unit(rng);
      if (a == kJump) s.p_DV += Eigen::Vector3d::Random();
      if (a == kBadQuaternion) s.q_DV.coeffs() *= 1.1;
      if (a == kBadCovariance) s.covariance[7] = -0.1;
      if (a == kTooFast) s.v_DV_mps *= 100.0;
      if (unit(rng) < 0.1) s.source = "usbl";
      const IntakeResult r = controller.offer_vehicle_state(s, clock + 0.05 * unit(rng));
      if (r.accepted()) vehicle_stamp = std::max(vehicle_stamp, s.stamp_s);
    }
    // The arm: ideal actuators, or missing / garbage states.
    if (a != kNoJointState) {
      JointStateSample js = joints;
      js.stamp_s = clock;
      if (a == kNanJointState) js.q[static_cast<int>(unit(rng) * n) % n] = kNaN;
      if (a == kWrongSizeJointState) js.q.conservativeResize(n - 1);
      if (a == kOldJointState) js.stamp_s = clock - 1.0;
      controller.offer_joint_state(js, clock);
    }
    if (a == kStart) {
      controller.start(unit(rng) < 0.9 ? servo_direction()
                                       : solver::ApproachDirection::FromDegrees(360.0 * unit(rng), 0.0),
                       clock);
      while (controller.preparation_solving()) {
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      }
    }
    if (a == kAbort) controller.abort(clock);
    if (a == kReset) controller.reset(clock);

    Setpoint sp;
    const TickResult r = controller.tick(now, &sp);
    ++totals->ticks;
    ++totals->per_phase[static_cast<int>(r.phase)];
    if (!r.wrote_setpoint) continue;
    ++totals->setpoints;
    if (have_last && !(sp.seq > last_seq)) return fail("seq not increasing");
    const double dt_step = std::isfinite(now) ? std::clamp(now - last_now, 0.0, 4.0 * kDt) : kDt;
    for (int i = 0; i < n; ++i) {
      const char* what = nullptr;
      if (!std::isfinite(sp.q[i]) || !std::isfinite(sp.qd[i]) || !std::isfinite(sp.qdd[i])) {
        what = "NaN/Inf";
      } else if (sp.q[i] < L.lower()[i] || sp.q[i] > L.upper()[i]) {
        what = "position";
      } else if (std::abs(sp.qd[i]) > L.velocity()[i] * (1.0 + 1e-12)) {
        what = "velocity";
      } else if (std::abs(sp.qdd[i]) > L.acceleration()[i] * (1.0 + 1e-12)) {
        what = "acceleration";
      } else if (have_last &&
                 std::abs(sp.qd[i] - last_qd[i]) > L.acceleration()[i] * std::max(dt_step, 0.0) * (1.0 + 1e-9) + 1e-12 &&
                 std::abs(sp.qd[i] - last_qd[i]) > L.acceleration()[i] * 4.0 * kDt * (1.0 + 1e-9)) {
        what = "velocity change between setpoints";
      }
      if (what != nullptr) {
        return fail(std::string(what) + " limit broken at tick " + std::to_string(k) + ", joint " +
                    std::to_string(i) + ", phase " + std::string(to_string(r.phase)) + ": q " +
                    std::to_string(sp.q[i]) + " qd " + std::to_string(sp.qd[i]) + " qdd " +
                    std::to_string(sp.qdd[i]));
      }
    }
    have_last = true;
    last_seq = sp.seq;
    last_qd = sp.qd;
    if (std::isfinite(now)) last_now = std::max(last_now, now);
    joints.q = sp.q;
    joints.qd = sp.qd;
  }
  return true;
}

TEST(DockingControllerProperty, NoSetpointLeavesALimitOrCarriesANanAndSeqIncreases) {
  Totals totals;
  rc::detail::TestParams params;
  params.seed = 20261215;
  params.maxSuccess = kEpisodes;
  params.maxSize = 100;
  params.disableShrinking = false;
  rc::detail::TestMetadata metadata;
  metadata.id = "docking_controller_limits";
  metadata.description = "no setpoint beyond limits, no NaN, seq increasing";
  const rc::detail::TestResult result = rc::detail::checkTestable(
      [&] {
        const auto actions = *rc::gen::container<std::vector<std::uint8_t>>(
            kTicksPerEpisode, rc::gen::arbitrary<std::uint8_t>());
        const auto seed = *rc::gen::arbitrary<std::uint64_t>();
        std::string failure;
        if (!run_episode(actions, seed, &totals, &failure)) RC_FAIL(failure);
      },
      metadata, params);
  std::ostringstream message;
  rc::detail::printResultMessage(result, message);
  EXPECT_TRUE(result.template is<rc::detail::SuccessResult>()) << message.str();
  std::cout << totals.ticks << " ticks, " << totals.setpoints << " setpoints; per phase:";
  for (int p = 0; p < 7; ++p) std::cout << ' ' << to_string(Phase(p)) << ' ' << totals.per_phase[p];
  std::cout << '\n';
  EXPECT_GE(totals.ticks, 1000000);
  // The episodes must exercise the servoing path, or the property says little.
  EXPECT_GT(totals.per_phase[static_cast<int>(Phase::kServoing)], totals.ticks / 20);
  EXPECT_GT(totals.per_phase[static_cast<int>(Phase::kDocking)] +
                totals.per_phase[static_cast<int>(Phase::kDocked)], 0);
  EXPECT_GT(totals.per_phase[static_cast<int>(Phase::kFallback)], totals.ticks / 50);
}

}  // namespace
}  // namespace dockplan::planner::docking
