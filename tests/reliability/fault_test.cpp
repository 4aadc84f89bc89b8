// Faults survived by the docking service, each in its own test on its own domain (the suite runs
// inside `unshare -n`, loopback only): the bridge's process killed mid-servoing, the service's
// process killed mid-servoing, and a vehicle whose state drops out, bursts, repeats, goes back in
// time and jumps its clock back. After each, /dev/shm holds nothing of ours (ShmGuard).

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "docking_rig.hpp"
#include "dockplan/msg/AuvState.h"
#include "dockplan/msg/AuvStatePubSubTypes.h"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "scripted_vehicle.hpp"
#include "sensor_msgs/msg/JointState.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "shm_guard.hpp"
#include "small_analysis.hpp"
#include "test_domain.hpp"

namespace dockplan {
namespace {

using namespace std::chrono_literals;
namespace C = msg::DockingStatus_Constants;
namespace R = msg::CommandRequest_Constants;
using testing::Child;
using testing::CycledBridge;
using testing::StatusRecorder;

constexpr double kRateHz = 100.0;     // the controller's and the bridges' rate
// Timeouts well above a loaded machine's scheduling stalls (the suite runs tests in parallel on
// two cores): a stall must not look like the fault under test.
constexpr double kWatchdogS = 0.3;            // the bridges' watchdog
constexpr double kJointStateTimeoutS = 1.0;   // the controller's
constexpr double kSpeedMps = 0.4;     // the vehicle's approach speed
constexpr double kLeadS = 60.0;       // START this long before capture: servoing all test long

std::string docking_study() { return std::string(DOCKPLAN_SOURCE_DIR) + "/models/studies/docking.yaml"; }

class FaultTest : public ::testing::Test {
 protected:
  void TearDown() override { shm.check(); }

  std::unique_ptr<Child> serve(double state_timeout_s = 1.0) {
    return std::make_unique<Child>(std::vector<std::string>{
        DOCKPLAN_EXECUTABLE, "serve", "--study", docking_study(), "--domain", d, "--on-demand-bound-deg", "0",
        "--rate", std::to_string(kRateHz), "--state-timeout", std::to_string(state_timeout_s),
        "--joint-state-timeout", std::to_string(kJointStateTimeoutS)});
  }
  std::unique_ptr<Child> bridge_process() {
    return std::make_unique<Child>(std::vector<std::string>{
        DOCKPLAN_EXECUTABLE, "bridge", "--device", "mock", "--model", testing::reference_urdf(), "--rate",
        std::to_string(kRateHz), "--watchdog", std::to_string(kWatchdogS), "--initial-position", "0", "80",
        "-150", "0", "0", "--domain", d});
  }
  std::unique_ptr<Child> vehicle_process() {
    return std::make_unique<Child>(std::vector<std::string>{
        DOCKPLAN_EXECUTABLE, "vehicle", "--heading", "180", "--pitch", "0", "--offset", std::to_string(centre_u),
        std::to_string(centre_v), "--start-s", std::to_string(s_grasp - kSpeedMps * kLeadS), "--speed",
        std::to_string(kSpeedMps), "--lateral-speed", std::to_string(drift), "--rate", "10", "--domain", d,
        "--duration", "300"});
  }
  // Kills a child with SIGKILL, its /dev/shm segments noted for the guard (Child removes them).
  void kill9(std::unique_ptr<Child>& child) {
    if (child->noted_segments().empty()) child->note_segments();
    shm.watch(*child);
    child.reset();
  }
  // Notes a child's own segments once it is up and before any later child starts (a later
  // child's segment, which this one maps too, must not be removed when this one is killed).
  void noted_when_up(Child& child) {
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(200ms);
      child.note_segments();
      if (!child.noted_segments().empty()) break;
    }
  }
  // The service's optimal path of 180°/0°, where the vehicles go.
  void ask_plan(transport::PlanClient& plans) {
    const auto plan = plans.plan(testing::query(std::numbers::pi, 0.0), 30s);
    ASSERT_EQ(plan.call, transport::CallStatus::kOk);
    ASSERT_TRUE(plan.answer.inscribed && plan.answer.nominal);
    centre_u = plan.answer.inscribed->u_m;
    centre_v = plan.answer.inscribed->v_m;
    s_grasp = plan.answer.nominal->s_m;
    drift = std::min(0.01, 0.2 * plan.answer.inscribed->guaranteed_offset_m / kLeadS);
  }
  // START, retried while the controller has no joint state yet (a bridge just matched).
  transport::CommandResult start(transport::CommandClient& commands) {
    transport::CommandResult r;
    for (int attempt = 0; attempt < 50; ++attempt) {
      r = commands.send(R::START, std::numbers::pi, 0.0, 10s);
      if (r.call != transport::CallStatus::kOk || r.accepted || r.message.find("before any joint state") == std::string::npos) break;
      std::this_thread::sleep_for(200ms);
    }
    return r;
  }

  testing::ShmGuard shm;
  int domain = testing::claim_test_domain();
  std::string d = std::to_string(domain);
  solver::KinematicChain chain = testing::reference_chain();
  double centre_u = 0.0, centre_v = 0.0, s_grasp = 0.0, drift = 0.0;
};

transport::ParticipantOptions on(int domain) {
  transport::ParticipantOptions o;
  o.domain_id = domain;
  return o;
}

// Samples of rt/dockplan/auv_state seen here: the vehicle process is discovered and streaming.
class VehicleSamples {
 public:
  explicit VehicleSamples(transport::Participant& participant)
      : reader_(participant, transport::topics::kAuvState, transport::qos::kStream,
                [this](msg::AuvState&, const eprosima::fastdds::dds::SampleInfo&) { ++count_; }) {}
  bool wait_for(std::uint64_t count, std::chrono::seconds timeout) {
    return CycledBridge::wait_until([&] { return count_.load() >= count; }, timeout);
  }

 private:
  std::atomic<std::uint64_t> count_{0};
  transport::Reader<msg::AuvStatePubSubType> reader_;
};

// The writers of rt/dockplan/joint_states seen so far (one per bridge process).
class JointStateWriters {
 public:
  explicit JointStateWriters(transport::Participant& participant)
      : reader_(participant, transport::topics::kJointStates, transport::qos::kState,
                [this](sensor_msgs::msg::JointState&, const eprosima::fastdds::dds::SampleInfo& info) {
                  std::lock_guard lock(mutex_);
                  const auto guid = info.sample_identity.writer_guid();
                  if (std::find(writers_.begin(), writers_.end(), guid) == writers_.end()) writers_.push_back(guid);
                }) {}
  std::size_t writers() {
    std::lock_guard lock(mutex_);
    return writers_.size();
  }

 private:
  std::mutex mutex_;
  std::vector<eprosima::fastrtps::rtps::GUID_t> writers_;
  transport::Reader<sensor_msgs::msg::JointStatePubSubType> reader_;
};

// Every setpoint within the position, velocity and acceleration limits, and consecutive ones
// (sequence numbers one apart, from one writer) at most one tick's limit step apart: the step the
// limits allow over the tick between their stamps (a late tick on a loaded machine is longer).
void expect_within_limits(const std::vector<CycledBridge::Received>& setpoints,
                          const std::vector<hardware::AxisSpec>& axes) {
  const double dt = 1.0 / kRateHz;
  std::size_t checked = 0;
  for (std::size_t k = 0; k < setpoints.size(); ++k) {
    const auto& s = setpoints[k];
    ASSERT_EQ(s.position.size(), axes.size());
    for (std::size_t i = 0; i < axes.size(); ++i) {
      EXPECT_GE(s.position[i], axes[i].lower - 1e-9) << axes[i].name << " seq " << s.seq;
      EXPECT_LE(s.position[i], axes[i].upper + 1e-9) << axes[i].name << " seq " << s.seq;
      EXPECT_LE(std::abs(s.velocity[i]), axes[i].max_velocity + 1e-9) << axes[i].name << " seq " << s.seq;
      EXPECT_LE(std::abs(s.acceleration[i]), axes[i].max_acceleration + 1e-9) << axes[i].name << " seq " << s.seq;
    }
    if (k == 0 || setpoints[k - 1].writer != s.writer || setpoints[k - 1].seq + 1 != s.seq) continue;
    const double tick = std::max(dt, s.stamp_s - setpoints[k - 1].stamp_s);
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const double step = axes[i].max_velocity * tick + 0.5 * axes[i].max_acceleration * tick * tick + 1e-9;
      EXPECT_LE(std::abs(s.position[i] - setpoints[k - 1].position[i]), step)
          << axes[i].name << " seq " << s.seq << ", tick " << tick << " s";
      if (::testing::Test::HasFailure()) return;
    }
    ++checked;
  }
  EXPECT_GT(checked, 0u) << "no consecutive setpoints to check";
}

// kill -9 of the bridge's process while servoing: the controller's joint states go stale →
// FALLBACK with that reason. A new bridge process: RESET and START work again.
TEST_F(FaultTest, BridgeKilledMidServoingFallsBackAndARestartedBridgeServesAgain) {
  // This process's participants first: a child started later maps their segments, and killing
  // it removes only what it created.
  transport::Participant participant(on(domain), "fault test operator");
  auto service = serve();
  StatusRecorder status(participant);
  JointStateWriters joint_states(participant);
  transport::CommandClient commands(participant);
  transport::PlanClient plans(participant);
  ASSERT_TRUE(commands.wait_for_service(300s)) << "serve did not come up";
  ask_plan(plans);
  if (HasFatalFailure()) return;
  auto bridge = bridge_process();
  noted_when_up(*bridge);
  VehicleSamples vehicle_samples(participant);
  auto vehicle = vehicle_process();
  noted_when_up(*vehicle);
  ASSERT_TRUE(vehicle_samples.wait_for(5, 30s)) << "the vehicle's states do not flow";
  std::this_thread::sleep_for(1s);  // the service has them too

  const auto started = start(commands);
  ASSERT_EQ(started.call, transport::CallStatus::kOk);
  ASSERT_TRUE(started.accepted) << started.message;
  ASSERT_TRUE(status.wait_for(C::SERVOING, 60s)) << status.describe();
  std::this_thread::sleep_for(1500ms);
  ASSERT_EQ(status.latest().phase(), C::SERVOING) << "not servoing steadily before the kill: " << status.describe();

  const std::size_t mark = status.size();
  kill9(bridge);
  ASSERT_TRUE(status.wait_for(C::FALLBACK, 10s, mark)) << status.describe();
  const auto fallback = status.first(C::FALLBACK, mark);
  EXPECT_NE(fallback.reason().find("joint states stale"), std::string::npos) << fallback.reason();

  bridge = bridge_process();
  // The new bridge's joint states flow before RESET and START (the controller accepts START on
  // the dead bridge's last state and would fall back in PREPARATION at once).
  ASSERT_TRUE(CycledBridge::wait_until([&] { return joint_states.writers() >= 2; }, 30s))
      << "no joint states from the restarted bridge";
  std::this_thread::sleep_for(500ms);
  const auto reset = commands.send(R::RESET, 0.0, 0.0, 10s);
  ASSERT_EQ(reset.call, transport::CallStatus::kOk);
  EXPECT_TRUE(reset.accepted) << reset.message;
  const std::size_t second = status.size();
  ASSERT_TRUE(status.wait_for(C::IDLE, 10s, mark)) << status.describe();
  const auto again = start(commands);
  ASSERT_EQ(again.call, transport::CallStatus::kOk);
  ASSERT_TRUE(again.accepted) << again.message;
  EXPECT_TRUE(status.wait_for(C::SERVOING, 60s, second)) << status.describe();

  const auto abort = commands.send(R::ABORT, 0.0, 0.0, 10s);
  EXPECT_TRUE(abort.accepted) << abort.message;
  bridge->note_segments();
  shm.watch(*bridge);
  EXPECT_EQ(bridge->stop(SIGTERM, 20s), 0);
  vehicle->note_segments();
  shm.watch(*vehicle);
  service->note_segments();
  shm.watch(*service);
  EXPECT_EQ(service->stop(SIGTERM, 30s), 0);
}

// kill -9 of the service while servoing: the bridge holds at the first cycle past its watchdog
// (within the watchdog plus one cycle of the last setpoint) and keeps the arm still. A restarted
// service publishes IDLE to this late reader (transient local), and its first setpoint after
// START starts from the measured joint state: no jump beyond one tick's limit step.
TEST_F(FaultTest, ServiceKilledMidServoingTheBridgeHoldsAndARestartContinuesFromTheMeasuredState) {
  transport::Participant participant(on(domain), "fault test operator");
  transport::Participant bridge_participant(on(domain), "fault test bridge");
  auto service = serve();
  CycledBridge bridge(bridge_participant, chain, kRateHz, kWatchdogS);
  StatusRecorder status(participant);
  transport::CommandClient commands(participant);
  transport::PlanClient plans(participant);
  ASSERT_TRUE(commands.wait_for_service(300s)) << "serve did not come up";
  ask_plan(plans);
  if (HasFatalFailure()) return;
  noted_when_up(*service);
  VehicleSamples vehicle_samples(participant);
  auto vehicle = vehicle_process();
  noted_when_up(*vehicle);
  ASSERT_TRUE(vehicle_samples.wait_for(5, 30s)) << "the vehicle's states do not flow";
  std::this_thread::sleep_for(1s);  // the service has them too
  const auto started = start(commands);
  ASSERT_TRUE(started.accepted) << started.message;
  ASSERT_TRUE(status.wait_for(C::SERVOING, 60s)) << status.describe();
  const auto streaming = bridge.counters().received;
  ASSERT_TRUE(CycledBridge::wait_until([&] { const auto c = bridge.last_cycle(); return c.received >= streaming + 50 && !c.holding; }, 20s))
      << "the setpoints do not stream while servoing";

  const double killed_at = bridge.seconds();
  kill9(service);
  ASSERT_TRUE(CycledBridge::wait_until([&] { const auto c = bridge.last_cycle(); return c.t_s > killed_at && c.holding; }, 10s))
      << "the bridge never held after the service died";
  std::this_thread::sleep_for(500ms);  // the hold goes on
  {
    const auto cycles = bridge.cycles();
    auto hold = std::find_if(cycles.begin(), cycles.end(), [&](const auto& c) { return c.t_s > killed_at && c.holding; });
    ASSERT_NE(hold, cycles.end());
    ASSERT_NE(hold, cycles.begin());
    const auto before = hold - 1;
    ASSERT_FALSE(before->holding) << "held before the kill";
    // The watchdog fired at the first cycle past its timeout: the cycle before was within it.
    EXPECT_LE(before->t_s - hold->last_setpoint_s, kWatchdogS + 1e-9);
    EXPECT_GT(hold->t_s - hold->last_setpoint_s, kWatchdogS);
    // Held still: from the cycle after the hold on, the device reads the held command.
    ASSERT_GT(cycles.end() - hold, 10) << "too few cycles after the hold";
    for (auto c = hold + 1; c != cycles.end(); ++c) {
      ASSERT_TRUE(c->holding) << "at " << c->t_s << " s";
      ASSERT_EQ(c->position, (hold + 1)->position) << "the arm moved while holding, at " << c->t_s << " s";
    }
    RecordProperty("hold_after_last_setpoint_s", std::to_string(hold->t_s - hold->last_setpoint_s));
  }
  // The dead service stays matched until its lease (3 s) ends; a request sent to it before then
  // would be lost. Restart after that, as an operator would see the service gone first.
  std::this_thread::sleep_until(std::chrono::steady_clock::now() +
                                std::chrono::duration<double>(std::max(0.0, killed_at + 4.0 - bridge.seconds())));
  const auto old_setpoints = bridge.received();
  ASSERT_FALSE(old_setpoints.empty());
  const auto old_writer = old_setpoints.back().writer;

  const std::size_t mark = status.size();
  service = serve();
  ASSERT_TRUE(status.wait_for(C::IDLE, 300s, mark)) << status.describe();
  EXPECT_EQ(status.entries().at(mark).phase(), C::IDLE) << "the restarted service's first status: " << status.describe();
  ASSERT_TRUE(commands.wait_for_service(60s));
  const double start_at = bridge.seconds();
  const auto restarted = start(commands);
  ASSERT_TRUE(restarted.accepted) << restarted.message;
  ASSERT_TRUE(status.wait_for(C::PREPARATION, 30s, mark)) << status.describe();
  ASSERT_TRUE(CycledBridge::wait_until([&] {
    const auto r = bridge.received();
    return std::count_if(r.begin(), r.end(), [&](const auto& s) { return s.writer != old_writer && s.t_s > start_at; }) > 20;
  }, 30s)) << "no setpoints from the restarted service";

  const auto setpoints = bridge.received();
  const auto cycles = bridge.cycles();
  const auto first = std::find_if(setpoints.begin(), setpoints.end(),
                                  [&](const auto& s) { return s.writer != old_writer && s.t_s > start_at; });
  ASSERT_NE(first, setpoints.end());
  // The measured state when it arrived: the device's position at the last cycle before.
  auto measured = std::find_if(cycles.rbegin(), cycles.rend(), [&](const auto& c) { return c.t_s <= first->t_s; });
  ASSERT_NE(measured, cycles.rend());
  const auto& axes = bridge.axes();
  const double dt = 1.0 / kRateHz;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const double step = axes[i].max_velocity * dt + 0.5 * axes[i].max_acceleration * dt * dt + 1e-9;
    EXPECT_LE(std::abs(first->position[i] - measured->position[i]), step)
        << axes[i].name << ": the first setpoint after START jumps from the measured " << measured->position[i]
        << " to " << first->position[i];
  }
  expect_within_limits(setpoints, axes);
  EXPECT_EQ(bridge.counters().refused, 0u) << bridge.counters().last_refusal;

  EXPECT_TRUE(commands.send(R::ABORT, 0.0, 0.0, 10s).accepted);
  vehicle->note_segments();
  shm.watch(*vehicle);
  service->note_segments();
  shm.watch(*service);
  EXPECT_EQ(service->stop(SIGTERM, 30s), 0);
}

// The vehicle's navigation misbehaves while servoing: a dropout shorter than the state timeout,
// a burst of 100 samples, a repeated older stamp and a duplicate stamp, then its clock jumps back.
// The service never crashes nor sends a setpoint outside the limits; it keeps SERVOING through the
// first three, counts the bad stamps as rejected, and falls back on the stale state after the jump.
TEST_F(FaultTest, VehicleStateDropoutsBurstsReorderedStampsAndAClockJumpBack) {
  constexpr double kStateTimeoutS = 1.0;
  transport::Participant participant(on(domain), "fault test operator");
  transport::Participant bridge_participant(on(domain), "fault test bridge");
  auto service = serve(kStateTimeoutS);
  CycledBridge bridge(bridge_participant, chain, kRateHz, kWatchdogS);
  StatusRecorder status(participant);
  transport::CommandClient commands(participant);
  transport::PlanClient plans(participant);
  transport::Writer<msg::AuvStatePubSubType> navigation(participant, transport::topics::kAuvState,
                                                        transport::qos::kStream);
  ASSERT_TRUE(commands.wait_for_service(300s)) << "serve did not come up";
  ask_plan(plans);
  if (HasFatalFailure()) return;

  const auto direction = solver::ApproachDirection::FromDegrees(180.0, 0.0);
  const Eigen::Vector3d p_DR = chain.X_R_fixed("base_link").translation();
  const apps::ScriptedVehicle script{direction, p_DR, centre_u, centre_v, s_grasp - kSpeedMps * kLeadS,
                                     kSpeedMps, drift, 0.0, 20.0};
  const double t0 = transport::WallClockSeconds();
  std::atomic<bool> streaming{true}, stop{false};
  std::atomic<double> clock_shift_s{0.0};
  std::mutex send_mutex;
  msg::AuvState message;
  // stamp = t0 + t + shift: the vehicle's clock, which the service compares with its own.
  auto send = [&](double t, double stamp_s) {
    std::lock_guard lock(send_mutex);
    transport::ToAuvState(script.at(t, stamp_s, "usbl"), &message);
    navigation.write(message);
  };
  std::thread navigator([&] {
    while (!stop) {
      if (streaming) {
        const double t = transport::WallClockSeconds() - t0;
        send(t, t0 + t + clock_shift_s.load());
      }
      std::this_thread::sleep_for(100ms);
    }
  });
  struct Join {
    std::thread& t;
    std::atomic<bool>& stop;
    ~Join() {
      stop = true;
      t.join();
    }
  } join{navigator, stop};

  std::this_thread::sleep_for(1s);
  const auto started = start(commands);
  ASSERT_TRUE(started.accepted) << started.message;
  ASSERT_TRUE(status.wait_for(C::SERVOING, 60s)) << status.describe();
  const std::size_t servoing = status.size();

  // 1. A dropout of 0.3 s, well inside the 1 s state timeout.
  streaming = false;
  std::this_thread::sleep_for(300ms);
  streaming = true;
  std::this_thread::sleep_for(1s);
  EXPECT_FALSE(status.wait_for(C::FALLBACK, 0s, servoing)) << status.describe();

  // 2. A burst of 100 samples, stamps 1 ms apart.
  streaming = false;
  for (int k = 0; k < 100; ++k) {
    const double t = transport::WallClockSeconds() - t0;
    send(t, t0 + t);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  streaming = true;
  std::this_thread::sleep_for(1s);
  EXPECT_FALSE(status.wait_for(C::FALLBACK, 0s, servoing)) << status.describe();

  // 3. An older stamp after a newer one, and the newer one again: both refused and counted.
  ASSERT_TRUE(status.wait_statuses(2, 10s));
  const std::uint64_t rejected_before = status.latest().rejected_samples();
  streaming = false;
  std::this_thread::sleep_for(150ms);
  const double ta = transport::WallClockSeconds() - t0;
  send(ta, t0 + ta);
  std::this_thread::sleep_for(50ms);
  const double tb = transport::WallClockSeconds() - t0;
  send(tb, t0 + tb);
  std::this_thread::sleep_for(50ms);
  send(ta, t0 + ta);  // reordered: older than the last
  std::this_thread::sleep_for(50ms);
  send(tb, t0 + tb);  // duplicate
  std::this_thread::sleep_for(50ms);
  streaming = true;
  ASSERT_TRUE(status.wait_statuses(3, 10s));
  const std::uint64_t rejected = status.latest().rejected_samples() - rejected_before;
  EXPECT_GE(rejected, 1u) << "neither the reordered nor the duplicate stamp was refused";
  EXPECT_LE(rejected, 2u);
  EXPECT_FALSE(status.wait_for(C::FALLBACK, 0s, servoing)) << status.describe();
  EXPECT_EQ(status.latest().phase(), C::SERVOING) << status.describe();

  // 4. The vehicle's clock jumps back 30 s: every later sample is older than the last accepted.
  const std::uint64_t rejected_at_jump = status.latest().rejected_samples();
  clock_shift_s = -30.0;
  ASSERT_TRUE(status.wait_for(C::FALLBACK, 20s, servoing)) << status.describe();
  const auto fallback = status.first(C::FALLBACK, servoing);
  EXPECT_NE(fallback.reason().find("vehicle state stale"), std::string::npos) << fallback.reason();
  ASSERT_TRUE(status.wait_statuses(2, 10s));
  EXPECT_GT(status.latest().rejected_samples(), rejected_at_jump);

  EXPECT_TRUE(service->running()) << "the service died";
  expect_within_limits(bridge.received(), bridge.axes());
  EXPECT_EQ(bridge.counters().refused, 0u) << bridge.counters().last_refusal;
  const auto reset = commands.send(R::RESET, 0.0, 0.0, 10s);
  EXPECT_TRUE(reset.accepted) << reset.message;
  service->note_segments();
  shm.watch(*service);
  EXPECT_EQ(service->stop(SIGTERM, 30s), 0);
}

}  // namespace
}  // namespace dockplan
