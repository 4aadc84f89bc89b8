// Test helper process: publishes a joint-setpoint ramp on rt/dockplan/joint_setpoint at 100 Hz
// until killed (at most 60 s), so a test can SIGKILL the setpoint stream's source.
// Usage: setpoint_publisher DOMAIN VELOCITY NAME...

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/topic.hpp"
#include "dockplan/transport/topic_qos.hpp"

int main(int argc, char** argv) {
  if (argc < 4) return 2;
  dockplan::transport::ParticipantOptions options;
  options.domain_id = std::atoi(argv[1]);
  const double velocity = std::atof(argv[2]);
  dockplan::transport::Participant participant(options, "setpoint publisher");
  dockplan::transport::Writer<dockplan::msg::JointSetpointPubSubType> writer(
      participant, dockplan::transport::topics::kJointSetpoint, dockplan::transport::qos::kStream);
  dockplan::msg::JointSetpoint sp;
  for (int i = 3; i < argc; ++i) sp.names().push_back(argv[i]);
  const auto n = sp.names().size();
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < 6000; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    sp.seq(k);
    sp.position(std::vector<double>(n, -1.0 + velocity * t));
    sp.velocity(std::vector<double>(n, velocity));
    sp.acceleration(std::vector<double>(n, 0.0));
    writer.write(sp);
    std::this_thread::sleep_until(start + std::chrono::milliseconds(10 * (k + 1)));
  }
  return 0;
}
