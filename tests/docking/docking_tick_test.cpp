// The servo tick's real-time promises on the reference arm: no heap allocation in a tick after
// the first of a run (counted by replacing the global operator new in this test binary), and its
// time per tick (printed, never asserted: DISABLED_ test, run with --gtest_also_run_disabled_tests
// in a Release build).

#include "dockplan/planner/docking/docking_controller.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "servo_fixture.hpp"

namespace {
std::atomic<long long> g_allocations{0};
thread_local bool t_counting = false;
}  // namespace

void* operator new(std::size_t size) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace dockplan::planner::docking {
namespace {

using testing::servo_analysis;
using testing::servo_chain;
using testing::servo_direction;
using testing::servo_nominal;
using testing::SimulatedVehicle;

constexpr double kDt = 0.01;

// A vehicle hovering 2 m before the grasp point, weaving slowly across paths of Q: the controller
// stays in SERVOING, re-solving IK for a moving predicted path every tick.
VehicleStateSample weaving_vehicle(double t) {
  SimulatedVehicle v;
  v.s0_m = servo_nominal().s_m - 2.0;
  v.approach_speed_mps = 0.0;
  v.drift_from_s = 1e300;
  VehicleStateSample s = v.sample(t);
  const solver::ApproachDirection d = servo_direction();
  s.p_DV += 0.1 * std::sin(0.5 * t) * d.h() + 0.05 * std::cos(0.3 * t) * d.w();
  s.v_DV_mps = 0.05 * std::cos(0.5 * t) * d.h() - 0.015 * std::sin(0.3 * t) * d.w();
  return s;
}

// A vehicle 3.5 m before the grasp point approaching at 0.4 m/s whose navigation jumps 0.2 m
// sideways at 3 s: the filter restarts and the controller re-plans.
VehicleStateSample jumping_vehicle(double t) {
  SimulatedVehicle v;
  v.s0_m = servo_nominal().s_m - 3.5;
  v.approach_speed_mps = 0.4;
  v.drift_from_s = 1e300;
  v.u0_m = t >= 3.0 ? -0.2 : 0.0;
  return v.sample(t);
}

// Runs PREPARATION to SERVOING, then `ticks` servo ticks; each tick's own duration into *times.
// wait_for_replans: after each tick, let a re-plan finish (simulated time outruns Ipopt).
void run_servoing(DockingController& controller, int ticks, std::vector<double>* times_us,
                  long long* allocations,
                  VehicleStateSample (*vehicle)(double) = weaving_vehicle,
                  bool wait_for_replans = false) {
  JointStateSample joints;
  joints.q = solver::JointVector::Map(servo_nominal().q.data(), 5);
  joints.q[1] += 0.1;
  joints.qd = solver::JointVector::Zero(5);
  ASSERT_TRUE(controller.offer_joint_state(joints, 0.0));
  ASSERT_TRUE(controller.start(servo_direction(), 0.0).accepted);
  while (controller.preparation_solving()) std::this_thread::yield();
  Setpoint sp;
  int k = 0;
  const auto tick = [&](bool measure) {
    const double now = k * kDt;
    if (k % 10 == 0) controller.offer_vehicle_state(vehicle(now), now);
    joints.stamp_s = now;
    if (k > 0) controller.offer_joint_state(joints, now);
    const auto t0 = std::chrono::steady_clock::now();
    t_counting = measure;
    const TickResult r = controller.tick(now, &sp);
    t_counting = false;
    const auto t1 = std::chrono::steady_clock::now();
    if (measure && times_us != nullptr) {
      times_us->push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    joints.q = sp.q;
    joints.qd = sp.qd;
    ++k;
    while (wait_for_replans && controller.replan_solving()) std::this_thread::yield();
    return r.phase;
  };
  while (tick(false) != Phase::kServoing && k < 2000) {
  }
  ASSERT_EQ(controller.status().phase, Phase::kServoing) << controller.status().reason;
  tick(false);  // the first tick of the phase may size what it keeps
  const long long before = g_allocations.load();
  for (int i = 0; i < ticks; ++i) {
    ASSERT_EQ(tick(true), Phase::kServoing) << controller.status().reason;
  }
  *allocations = g_allocations.load() - before;
}

TEST(DockingTick, TheAllocationCounterCounts) {
  const long long before = g_allocations.load();
  t_counting = true;
  auto* p = new std::vector<double>(100);
  t_counting = false;
  delete p;
  EXPECT_EQ(g_allocations.load() - before, 2);  // the vector and its buffer
}

TEST(DockingTick, ServoingAllocatesNothing) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  long long allocations = -1;
  run_servoing(controller, 2000, nullptr, &allocations);
  EXPECT_EQ(allocations, 0);
}

// Requesting a re-plan, picking it up and tracking it allocate nothing on the tick either (the
// worker allocates its plan; the counter counts the tick's thread only).
TEST(DockingTick, ReplanningAllocatesNothingInTheTick) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  long long allocations = -1;
  run_servoing(controller, 500, nullptr, &allocations, jumping_vehicle, true);
  const StatusSnapshot status = controller.status();
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(status.replans_requested, 1u);
  EXPECT_GE(status.replans, 1u);  // picked up and tracked
  EXPECT_EQ(status.replans + status.replans_dropped, status.replans_requested)
      << status.last_replan_drop;
  std::cout << "re-plans " << status.replans << " picked up, " << status.replans_dropped
            << " dropped (" << status.last_replan_drop << ")\n";
}

TEST(DockingTick, DISABLED_MeasureServoingTickTime) {
  DockingController controller(servo_chain(), servo_analysis(), nullptr, {});
  std::vector<double> times;
  times.reserve(100000);
  long long allocations = -1;
  run_servoing(controller, 100000, &times, &allocations);
  std::sort(times.begin(), times.end());
  const auto at = [&](double q) { return times[static_cast<std::size_t>(q * static_cast<double>(times.size() - 1))]; };
  std::cout << "servoing tick over " << times.size() << " ticks: p50 " << at(0.5) << " us, p99 "
            << at(0.99) << " us, max " << times.back() << " us; allocations " << allocations
            << "\n";
}

}  // namespace
}  // namespace dockplan::planner::docking
