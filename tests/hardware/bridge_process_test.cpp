// `dockplan bridge` as its own process: joint states with the URDF's names, a valid setpoint
// echoed by the mock device, a refused one not, and a clean exit on SIGTERM.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "../transport/test_domain.hpp"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/topic.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

extern char** environ;

namespace dockplan {
namespace {

using namespace std::chrono_literals;

TEST(BridgeProcess, MockBridgeEchoesValidSetpointsAndStopsOnSigterm) {
  const int domain = testing::claim_test_domain();
  std::vector<std::string> args{DOCKPLAN_EXECUTABLE, "bridge", "--device", "mock", "--model",
                                std::string(DOCKPLAN_SOURCE_DIR) + "/models/hitl_4dof.urdf",
                                "--domain", std::to_string(domain), "--rate", "200"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  struct Reap {
    pid_t pid;
    bool done = false;
    ~Reap() {
      if (!done) kill(pid, SIGKILL), waitpid(pid, nullptr, 0);
    }
  } reap{pid};

  transport::ParticipantOptions o;
  o.domain_id = domain;
  transport::Participant planner(o, "planner");
  std::mutex m;
  sensor_msgs::msg::JointState last;
  transport::Reader<sensor_msgs::msg::JointStatePubSubType> states(
      planner, transport::topics::kJointStates, transport::qos::kState,
      [&](sensor_msgs::msg::JointState& s, const eprosima::fastdds::dds::SampleInfo&) {
        std::lock_guard guard(m);
        last = s;
      });
  transport::Writer<msg::JointSetpointPubSubType> writer(planner, transport::topics::kJointSetpoint,
                                                           transport::qos::kStream);
  ASSERT_TRUE(writer.matched().wait_for_count(1, std::chrono::steady_clock::now() + 15s));
  msg::JointSetpoint sp;
  sp.names({"slew", "shoulder", "elbow", "wrist_yaw"});
  sp.position({0.1, 0.2, -0.3, 0.05});
  auto echoed = [&](double slew) {
    std::lock_guard guard(m);
    return last.position().size() == 4 && std::abs(last.position()[0] - slew) < 1e-12;
  };
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!echoed(0.1) && std::chrono::steady_clock::now() < deadline) {
    writer.write(sp);
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(echoed(0.1));
  {
    std::lock_guard guard(m);
    EXPECT_EQ(last.name()[3], "wrist_yaw");
    EXPECT_GT(last.header().stamp().sec(), 1700000000);  // wall-clock stamps
  }
  sp.position({0.1, 9.0, -0.3, 0.05});  // shoulder beyond its limit: refused, the arm stays
  for (int k = 0; k < 20; ++k) {
    writer.write(sp);
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(100ms);
  {
    std::lock_guard guard(m);
    EXPECT_DOUBLE_EQ(last.position()[1], 0.2);
  }
  kill(pid, SIGTERM);
  int status = -1;
  for (int k = 0; k < 500 && waitpid(pid, &status, WNOHANG) == 0; ++k) std::this_thread::sleep_for(10ms);
  reap.done = WIFEXITED(status);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace dockplan
