// The docking controller over loopback DDS, as an operator would run it: `dockplan serve` (with
// the controller) and `dockplan vehicle` (a scripted drifting AUV) as processes of their own, and
// in this process an ideal arm bridge (joint states = the last setpoint), a command client and a
// status reader. START → PREPARATION → SERVOING → DOCKED; then RESET, START again, and the
// vehicle's process killed with SIGKILL → FALLBACK because its state went stale.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "dockplan/msg/DockingStatus.h"
#include "dockplan/msg/DockingStatusPubSubTypes.h"
#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/transport/docking_conversions.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "dockplan/transport/stamp.hpp"
#include "dockplan/transport/topic.hpp"
#include "sensor_msgs/msg/JointState.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "small_analysis.hpp"
#include "test_domain.hpp"

namespace dockplan {
namespace {

using namespace std::chrono_literals;
namespace C = msg::DockingStatus_Constants;
using testing::Child;

std::string quick_study() { return std::string(DOCKPLAN_SOURCE_DIR) + "/models/studies/quick.yaml"; }

/// An ideal arm: publishes joint states equal to the last setpoint (q = 0 before the first), at
/// 100 Hz, and records every setpoint's sequence number and values.
class IdealBridge {
 public:
  IdealBridge(transport::Participant& participant, std::vector<std::string> names)
      : names_(std::move(names)),
        q_(names_.size(), 0.0),
        states_(participant, transport::topics::kJointStates, transport::qos::kState),
        setpoints_(participant, transport::topics::kJointSetpoint, transport::qos::kStream,
                   [this](msg::JointSetpoint& sp, const eprosima::fastdds::dds::SampleInfo&) {
                     std::lock_guard lock(mutex_);
                     if (sp.position().size() == names_.size()) q_ = sp.position();
                     seqs_.push_back(sp.seq());
                   }),
        thread_([this] { run(); }) {}
  ~IdealBridge() {
    stop_ = true;
    thread_.join();
  }
  std::vector<std::uint64_t> seqs() {
    std::lock_guard lock(mutex_);
    return seqs_;
  }

 private:
  void run() {
    sensor_msgs::msg::JointState state;
    state.name(names_);
    while (!stop_) {
      {
        std::lock_guard lock(mutex_);
        state.position(q_);
      }
      state.header().stamp(transport::ToStamp(transport::WallClockSeconds()));
      states_.write(state);
      std::this_thread::sleep_for(10ms);
    }
  }
  std::vector<std::string> names_;
  std::mutex mutex_;
  std::vector<double> q_;
  std::vector<std::uint64_t> seqs_;
  std::atomic<bool> stop_{false};
  transport::Writer<sensor_msgs::msg::JointStatePubSubType> states_;
  transport::Reader<msg::JointSetpointPubSubType> setpoints_;  // after what its callback uses
  std::thread thread_;
};

/// Every docking status with a new (phase, reason), in order.
class StatusLog {
 public:
  explicit StatusLog(transport::Participant& participant)
      : reader_(participant, transport::topics::kDockingStatus, transport::qos::kStatus,
                [this](msg::DockingStatus& s, const eprosima::fastdds::dds::SampleInfo&) {
                  std::lock_guard lock(mutex_);
                  if (log_.empty() || log_.back().phase() != s.phase() || log_.back().reason() != s.reason()) {
                    log_.push_back(s);
                  }
                  changed_.notify_all();
                }) {}
  /// True once a status with this phase arrived after the first `from` entries.
  bool wait_for(std::uint8_t phase, std::chrono::seconds timeout, std::size_t from = 0) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      return std::any_of(log_.begin() + static_cast<long>(std::min(from, log_.size())), log_.end(),
                         [&](const msg::DockingStatus& s) { return s.phase() == phase; });
    });
  }
  std::vector<msg::DockingStatus> entries() {
    std::lock_guard lock(mutex_);
    return log_;
  }
  std::string describe() {
    std::string out;
    for (const auto& s : entries()) out += transport::PhaseName(s.phase()) + " (" + s.reason() + "); ";
    return out;
  }

 private:
  transport::Reader<msg::DockingStatusPubSubType> reader_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<msg::DockingStatus> log_;
};

TEST(DockingProcessTest, StartDocksADriftingVehicleAndAKilledVehicleFallsBack) {
  const int domain = testing::claim_test_domain();
  const std::string d = std::to_string(domain);
  Child serve({DOCKPLAN_EXECUTABLE, "serve", "--study", quick_study(), "--domain", d,
               "--on-demand-bound-deg", "0", "--rate", "100", "--state-timeout", "0.5"});
  ASSERT_GT(serve.pid(), 0);

  transport::ParticipantOptions options;
  options.domain_id = domain;
  transport::Participant participant(options, "docking process test");
  const auto chain = testing::reference_chain();
  std::vector<std::string> names;
  for (const auto& joint : chain.joints()) names.push_back(joint.name);
  IdealBridge bridge(participant, names);
  StatusLog status(participant);
  transport::CommandClient commands(participant);
  transport::PlanClient plans(participant);
  ASSERT_TRUE(commands.wait_for_service(60s)) << "serve did not come up";

  // Where to send the vehicle: the optimal path of 180°/0°, from the service itself.
  const auto plan = plans.plan(testing::query(std::numbers::pi, 0.0), 10s);
  ASSERT_EQ(plan.call, transport::CallStatus::kOk);
  ASSERT_TRUE(plan.answer.inscribed && plan.answer.nominal);
  const auto& centre = *plan.answer.inscribed;
  const double s_grasp = plan.answer.nominal->s_m;
  // Capture about 8 s after start at 0.4 m/s; drift slow enough to stay well inside Q.
  const double speed = 0.4, lead_s = 8.0;
  const double drift = std::min(0.02, 0.3 * centre.guaranteed_offset_m / lead_s);
  auto vehicle = [&](double lead) {
    return std::make_unique<Child>(std::vector<std::string>{
        DOCKPLAN_EXECUTABLE, "vehicle", "--heading", "180", "--pitch", "0", "--offset",
        std::to_string(centre.u_m), std::to_string(centre.v_m), "--start-s",
        std::to_string(s_grasp - speed * lead), "--speed", std::to_string(speed), "--lateral-speed",
        std::to_string(drift), "--rate", "10", "--domain", d, "--duration", "60"});
  };

  auto first = vehicle(lead_s);
  std::this_thread::sleep_for(1s);  // a few samples in before START
  const auto started = commands.send(msg::CommandRequest_Constants::START, std::numbers::pi, 0.0, 10s);
  ASSERT_EQ(started.call, transport::CallStatus::kOk);
  ASSERT_TRUE(started.accepted) << started.message;
  EXPECT_TRUE(status.wait_for(C::PREPARATION, 10s)) << status.describe();
  EXPECT_TRUE(status.wait_for(C::SERVOING, 30s)) << status.describe();
  ASSERT_TRUE(status.wait_for(C::DOCKED, 40s)) << status.describe();

  // A second START while DOCKED is refused by name; RESET brings IDLE.
  const auto again = commands.send(msg::CommandRequest_Constants::START, std::numbers::pi, 0.0, 10s);
  ASSERT_EQ(again.call, transport::CallStatus::kOk);
  EXPECT_FALSE(again.accepted);
  EXPECT_NE(again.message.find("refused"), std::string::npos) << again.message;
  const auto reset = commands.send(msg::CommandRequest_Constants::RESET, 0.0, 0.0, 10s);
  ASSERT_TRUE(reset.accepted) << reset.message;
  first.reset();  // SIGKILL; the first vehicle has passed anyway

  const std::size_t mark = status.entries().size();
  auto second = vehicle(lead_s + 20.0);  // far away: still servoing when it dies
  std::this_thread::sleep_for(1s);
  const auto restarted = commands.send(msg::CommandRequest_Constants::START, std::numbers::pi, 0.0, 10s);
  ASSERT_TRUE(restarted.accepted) << restarted.message;
  ASSERT_TRUE(status.wait_for(C::SERVOING, 30s, mark)) << status.describe();
  second.reset();  // kill -9 of the AuvState publisher
  ASSERT_TRUE(status.wait_for(C::FALLBACK, 10s, mark)) << status.describe();
  const auto log = status.entries();
  const auto fallback = std::find_if(log.begin() + static_cast<long>(mark), log.end(),
                                     [](const msg::DockingStatus& s) { return s.phase() == C::FALLBACK; });
  ASSERT_NE(fallback, log.end());
  EXPECT_NE(fallback->reason().find("stale"), std::string::npos) << fallback->reason();

  // Setpoint sequence numbers only ever increase.
  const auto seqs = bridge.seqs();
  ASSERT_FALSE(seqs.empty());
  EXPECT_TRUE(std::is_sorted(seqs.begin(), seqs.end()));
  EXPECT_EQ(std::adjacent_find(seqs.begin(), seqs.end()), seqs.end());
  EXPECT_EQ(serve.stop(SIGTERM, 20s), 0);
}

}  // namespace
}  // namespace dockplan
