// The bridge with real loopback participants: joint states in the sensor_msgs layout with the
// URDF's names; refused setpoints (unknown name, NaN, beyond a limit, wrong count) counted and never
// written to the device; the watchdog holding within its timeout + one cycle after the setpoint
// publisher is SIGKILLed, decelerating within the acceleration limits; the gantry's bridge.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <limits>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "../transport/test_domain.hpp"
#include "dockplan/hardware/axis_bridge.hpp"
#include "dockplan/hardware/simulated_gantry.hpp"
#include "dockplan/msg/GantrySetpointPubSubTypes.h"
#include "dockplan/msg/GantryStatePubSubTypes.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/topic.hpp"
#include "recording_device.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

extern char** environ;

namespace dockplan {
namespace {

using namespace std::chrono_literals;
using hardware::BridgeOptions;

const std::string kUrdf = std::string(DOCKPLAN_SOURCE_DIR) + "/models/hitl_4dof.urdf";

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The per-participant /dev/shm segments a process maps (port segments, shared by every live
// participant, excluded): what a SIGKILLed child leaves behind for us to remove.
std::set<std::string> participant_segments(const std::string& pid) {
  std::ifstream maps("/proc/" + pid + "/maps");
  std::set<std::string> out;
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find("/dev/shm/");
    if (at == std::string::npos || line.find("fastrtps_port", at) != std::string::npos) continue;
    out.insert(line.substr(at));
    out.insert(line.substr(at) + "_el");
  }
  return out;
}

template <class Predicate>
bool eventually(Predicate predicate, std::chrono::milliseconds timeout = 5000ms) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

class BridgeTest : public ::testing::Test {
 protected:
  transport::ParticipantOptions options() const {
    transport::ParticipantOptions o;
    o.domain_id = testing::claim_test_domain();
    return o;
  }
  solver::KinematicChain chain = solver::KinematicChain::FromUrdfFile(kUrdf);
  std::vector<hardware::AxisSpec> axes = hardware::ArmAxes(chain);
  std::mutex lock;  // every device access off the cycle thread holds it
};

// Cycles a bridge at rate_hz on the steady clock until destroyed (declare it after the bridge and
// the device, so it stops first). Cycles run under `lock`.
class Cycler {
 public:
  template <class Bridge>
  Cycler(Bridge& bridge, double rate_hz, std::mutex& lock)
      : thread_([this, &bridge, rate_hz, &lock] {
          const double period = 1.0 / rate_hz;
          double last = steady_s();
          while (!stop_) {
            std::this_thread::sleep_for(std::chrono::duration<double>(period));
            std::lock_guard guard(lock);
            const double now = steady_s();
            bridge.cycle(now, now - last);
            last = now;
          }
        }) {}
  ~Cycler() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

msg::JointSetpoint setpoint(const std::vector<hardware::AxisSpec>& axes, double q, double v = 0.0) {
  msg::JointSetpoint sp;
  for (const auto& a : axes) {
    sp.names().push_back(a.name);
    sp.position().push_back(q);
    sp.velocity().push_back(v);
    sp.acceleration().push_back(0.0);
  }
  return sp;
}

TEST_F(BridgeTest, PublishesJointStatesAndRefusesBadSetpointsBeforeTheDevice) {
  const auto o = options();
  transport::Participant bridge_participant(o, "bridge");
  transport::Participant planner(o, "planner");
  testing::RecordingDevice device(axes);
  std::vector<std::string> refusals;
  std::mutex refusals_lock;
  BridgeOptions bo;
  bo.on_refused = [&](const std::string& why) {
    std::lock_guard guard(refusals_lock);
    refusals.push_back(why);
  };
  hardware::ArmBridge bridge(bridge_participant, device, bo);
  ASSERT_TRUE(bridge.start(steady_s()).ok());

  std::mutex states_lock;
  sensor_msgs::msg::JointState last_state;
  std::atomic<int> states{0};
  transport::Reader<sensor_msgs::msg::JointStatePubSubType> reader(
      planner, transport::topics::kJointStates, transport::qos::kState,
      [&](sensor_msgs::msg::JointState& s, const eprosima::fastdds::dds::SampleInfo&) {
        std::lock_guard guard(states_lock);
        last_state = s;
        ++states;
      });
  transport::Writer<msg::JointSetpointPubSubType> writer(planner, transport::topics::kJointSetpoint,
                                                           transport::qos::kStream);
  Cycler cycler(bridge, 200.0, lock);
  ASSERT_TRUE(writer.matched().wait_for_count(1, std::chrono::steady_clock::now() + 10s));
  ASSERT_TRUE(eventually([&] { return states > 0; }));
  {
    std::lock_guard guard(states_lock);
    ASSERT_EQ(last_state.name().size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(last_state.name()[i], chain.joint(static_cast<int>(i)).name);
    EXPECT_EQ(last_state.position().size(), 4u);
    EXPECT_EQ(last_state.velocity().size(), 4u);
    EXPECT_TRUE(last_state.effort().empty());
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<msg::JointSetpoint> bad;
  bad.push_back(setpoint(axes, 0.1));
  bad.back().names()[2] = "knee";                       // unknown name
  bad.push_back(setpoint(axes, 0.2));
  bad.back().position()[1] = nan;                       // NaN
  bad.push_back(setpoint(axes, 0.3));
  bad.back().position()[0] = axes[0].upper + 0.01;      // beyond the position limit
  bad.push_back(setpoint(axes, 0.4, 0.0));
  bad.back().velocity()[3] = axes[3].max_velocity * 1.1;  // beyond the velocity limit
  bad.push_back(setpoint(axes, 0.5));
  bad.back().acceleration()[2] = -axes[2].max_acceleration * 2.0;  // beyond the acceleration limit
  bad.push_back(setpoint(axes, 0.6));
  bad.back().position().pop_back();                     // wrong count
  // Best effort: each is resent until it is seen. Delivery is asynchronous, so a resend may be in
  // flight when the first copy is counted: every copy of a bad setpoint is refused, so the bridge
  // refuses at least one per bad setpoint and at most one per write.
  std::uint64_t bad_writes = 0;
  for (const auto& sp : bad) {
    const auto before = bridge.counters().received;
    ASSERT_TRUE(eventually([&] {
      writer.write(sp);
      ++bad_writes;
      return bridge.counters().received > before;
    }));
  }
  ASSERT_TRUE(eventually([&] { return bridge.counters().refused >= bad.size(); }));
  EXPECT_EQ(bridge.counters().refused, bridge.counters().received);
  EXPECT_LE(bridge.counters().refused, bad_writes);
  // Copies still in flight land within milliseconds: wait until nothing more arrives for 100 ms.
  ASSERT_TRUE(eventually([&] {
    const auto seen = bridge.counters().received;
    std::this_thread::sleep_for(100ms);
    return bridge.counters().received == seen;
  }));
  const auto refused_bad = bridge.counters().refused;
  {
    std::lock_guard guard(refusals_lock);
    bool unknown = false, not_finite = false, limit = false;
    for (const auto& why : refusals) {
      unknown |= why.find("unknown name 'knee'") != std::string::npos;
      not_finite |= why.find("position of 'shoulder' = nan: not finite") != std::string::npos;
      limit |= why.find("velocity of 'wrist_yaw'") != std::string::npos;
    }
    EXPECT_TRUE(unknown && not_finite && limit) << refusals.front();
  }
  {
    std::lock_guard guard(lock);
    for (const auto& w : device.written) {
      for (double q : w.position) {
        ASSERT_TRUE(std::isfinite(q));
        ASSERT_EQ(q, 0.0) << "a refused setpoint reached the device";  // only the hold at the start
      }
    }
  }

  // A valid setpoint does reach it, and comes back as the state.
  ASSERT_TRUE(eventually([&] {
    writer.write(setpoint(axes, 0.25));
    std::lock_guard guard(states_lock);
    return std::abs(last_state.position()[0] - 0.25) < 1e-9;
  }));
  EXPECT_EQ(bridge.counters().refused, refused_bad) << "a valid setpoint was refused";
}

// The setpoint publisher dies (SIGKILL) mid-ramp: within watchdog + one cycle the bridge holds,
// and the hold decelerates at no more than the acceleration limit to standstill.
TEST_F(BridgeTest, WatchdogHoldsAfterThePublisherIsKilled) {
  const auto o = options();
  transport::Participant bridge_participant(o, "bridge");
  testing::RecordingDevice device(axes);
  BridgeOptions bo;
  bo.gate.watchdog_s = 0.1;
  hardware::ArmBridge bridge(bridge_participant, device, bo);
  ASSERT_TRUE(bridge.start(steady_s()).ok());
  const double rate_hz = 100.0;
  Cycler cycler(bridge, rate_hz, lock);

  std::vector<std::string> args{SETPOINT_PUBLISHER, std::to_string(o.domain_id), "0.4"};
  for (const auto& a : axes) args.push_back(a.name);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Ours before the child exists: afterwards this process maps the child's segment too.
  const std::set<std::string> ours = participant_segments("self");
  pid_t child = -1;
  ASSERT_EQ(posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  // Kill it while the stream flows (on a loaded machine a stall of the publisher alone can trip
  // the watchdog earlier; that hold is not the one under test).
  const bool streaming = eventually([&] {
    const auto c = bridge.counters();
    std::lock_guard guard(lock);
    return c.received - c.refused >= 50 && !bridge.core().gate().holding();
  }, 15000ms);
  const std::set<std::string> theirs = participant_segments(std::to_string(child));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  for (const auto& path : theirs) {
    if (ours.count(path) == 0) std::filesystem::remove(path);
  }
  ASSERT_TRUE(streaming) << "the publisher's setpoints never arrived";
  {
    std::lock_guard guard(lock);
    ASSERT_FALSE(bridge.core().gate().holding());
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard guard(lock);
    return bridge.core().gate().holding();
  }));
  std::this_thread::sleep_for(500ms);  // long enough to come to rest from 0.4 rad/s at 3 rad/s²
  std::lock_guard guard(lock);
  const auto& gate = bridge.core().gate();
  const double silence = gate.hold_started_s() - gate.last_setpoint_s();
  // The clock here is the bridge's own cycle clock; one cycle is its nominal period plus the
  // scheduling jitter of this cycle, which we measure rather than assume.
  double longest_cycle = 0.0;
  double hold_velocity = 0.0;
  std::size_t hold_begin = 0;
  for (std::size_t k = 1; k < device.written.size(); ++k) {
    longest_cycle = std::max(longest_cycle, device.written[k].time_s - device.written[k - 1].time_s);
    if (device.written[k].time_s == gate.hold_started_s()) hold_begin = k;
  }
  EXPECT_GT(silence, bo.gate.watchdog_s);
  EXPECT_LE(silence, bo.gate.watchdog_s + longest_cycle + 1e-9);
  ASSERT_GT(hold_begin, 0u);
  hold_velocity = device.written[hold_begin - 1].velocity[0];
  EXPECT_NEAR(hold_velocity, 0.4, 1e-9);  // it was moving when the stream stopped
  for (std::size_t k = hold_begin; k < device.written.size(); ++k) {
    const auto& now = device.written[k];
    const auto& before = device.written[k - 1];
    const double dt = now.time_s - before.time_s;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      EXPECT_LE(std::abs(now.velocity[i] - before.velocity[i]), axes[i].max_acceleration * dt + 1e-9)
          << "cycle " << k << " axis " << axes[i].name;
      EXPECT_LE(std::abs(now.velocity[i]), std::abs(before.velocity[i]) + 1e-12);
    }
  }
  EXPECT_GT(device.written.size() - hold_begin, 2u);  // not an instant stop: it took cycles
  EXPECT_EQ(device.written.back().velocity[0], 0.0);
  EXPECT_EQ(bridge.counters().holds, 1u);  // holding from the start until the first setpoint is no watchdog hold
}

TEST_F(BridgeTest, GantryBridgeFollowsSetpointsAndPublishesItsState) {
  const auto o = options();
  transport::Participant bridge_participant(o, "gantry");
  transport::Participant scenario(o, "scenario");
  hardware::GantryConfig g;
  auto device = hardware::MakeSimulatedGantry(g, Eigen::Vector3d(2.0, 0.0, 0.0));
  hardware::GantryBridge bridge(bridge_participant, *device);
  ASSERT_TRUE(bridge.start(0.0).ok());
  std::mutex states_lock;
  msg::GantryState last;
  transport::Reader<msg::GantryStatePubSubType> reader(
      scenario, transport::topics::kGantryState, transport::qos::kState,
      [&](msg::GantryState& s, const eprosima::fastdds::dds::SampleInfo&) {
        std::lock_guard guard(states_lock);
        last = s;
      });
  transport::Writer<msg::GantrySetpointPubSubType> writer(scenario, transport::topics::kGantrySetpoint,
                                                            transport::qos::kState);
  ASSERT_TRUE(writer.matched().wait_for_count(1, std::chrono::steady_clock::now() + 10s));
  msg::GantrySetpoint sp;
  sp.axes({"x", "y", "z"});
  sp.position({1.9, 0.05, -0.02});
  // Simulated time: each cycle advances 10 ms, whatever the wall clock does.
  double t = 0.0;
  ASSERT_TRUE(eventually([&] {
    writer.write(sp);
    t += 0.01;
    bridge.cycle(t, 0.01);
    return bridge.counters().received > 0;
  }));
  for (int k = 0; k < 200; ++k) {
    if (k % 5 == 0) {  // within the watchdog (10 cycles); wait for delivery, so a loaded machine
                       // cannot make simulated time outrun the setpoint stream
      const auto before = bridge.counters().received;
      writer.write(sp);
      ASSERT_TRUE(eventually([&] { return bridge.counters().received > before; }));
    }
    t += 0.01;
    ASSERT_TRUE(bridge.cycle(t, 0.01).ok());
  }
  // Best effort, keep last 1: a burst of states may lose any one, so keep cycling (and sending the
  // setpoint within the watchdog) until one arrives.
  ASSERT_TRUE(eventually([&] {
    writer.write(sp);
    t += 0.01;
    bridge.cycle(t, 0.01);
    std::lock_guard guard(states_lock);
    return last.axes().size() == 3 && std::abs(last.position()[0] - 1.9) < 1e-3;
  }));
  std::lock_guard guard(states_lock);
  EXPECT_EQ(last.axes()[1], "y");
  EXPECT_NEAR(last.position()[1], 0.05, 1e-3);
  EXPECT_NEAR(last.position()[2], -0.02, 1e-3);
}

}  // namespace
}  // namespace dockplan
