// Another vendor's client against `dockplan serve`: cyclone_client (Eclipse Cyclone DDS's C API,
// types from the shipped DDS-level IDL by idlc) in this test's private DDS domain, over loopback
// only. Fresh clients each send one request right after matching and every first reply must
// arrive (Fast DDS's first heartbeat could reach a client before it knew the reply
// writer, and the reply was then taken for old history); replies equal `dockplan plan --json`;
// malformed requests get BAD_REQUEST; a late-joining docking_status reader gets the current
// status; joint states read in the sensor_msgs layout. Counts and waits are bounded; nothing here asserts wall time (round trips are printed).

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "child_process.hpp"
#include "small_analysis.hpp"
#include "test_domain.hpp"

namespace dockplan {
namespace {

using namespace std::chrono_literals;
using testing::Child;

// Cyclone's configuration: loopback only, no multicast, unicast discovery of the peers on this
// host (the service's Fast DDS participant among them). Nothing may leave the host.
constexpr const char* kCycloneConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

// Runs a program to completion (each mode of cyclone_client bounds its own waits) and returns its
// standard output and exit code.
std::pair<std::string, int> run(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[8192];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {output, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

// A double on a command line, to the last bit (std::to_string keeps 6 digits).
std::string exact(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::vector<nlohmann::json> json_lines(const std::string& output) {
  std::vector<nlohmann::json> out;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == '{') out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

// Equal as `plan --json` prints them: strings, booleans and nulls exactly, numbers to within the
// last bits (the CLI rebuilds the TCP pose from a rotation matrix, the C client prints the wire's
// quaternion; a quaternion and its negation are the same rotation).
void expect_same(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-12 * std::max(1.0, std::abs(b.get<double>()))) << path;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << path << ": " << a << " vs " << b;
  if (a.is_object()) {
    EXPECT_EQ(a.size(), b.size()) << path;
    for (const auto& [key, value] : b.items()) {
      ASSERT_TRUE(a.contains(key)) << path << "." << key;
      if (key == "tcp_quaternion_xyzw" && a[key].size() == 4 && b[key].size() == 4 &&
          a[key][3].get<double>() * b[key][3].get<double>() < 0) {
        nlohmann::json negated = a[key];
        for (auto& x : negated) x = -x.get<double>();
        expect_same(negated, value, path + "." + key);
      } else {
        expect_same(a[key], value, path + "." + key);
      }
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i) expect_same(a[i], b[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

class CycloneInteropTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ::setenv("CYCLONEDDS_URI", kCycloneConfig, 1); }

  void SetUp() override {
    analysis.model_sha256 = planner::file_sha256(testing::reference_urdf());
    analysis.limits_sha256 =
        planner::file_sha256(std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.joint_limits.yaml");
    dir = std::filesystem::temp_directory_path() / ("dockplan-cyclone-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    analysis_file = (dir / "analysis.json").string();
    std::ofstream out(analysis_file);
    planner::write_analysis_json(analysis, out);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  // Over UDP on 127.0.0.1: the only transport the two vendors share.
  std::unique_ptr<Child> serve() {
    return std::make_unique<Child>(std::vector<std::string>{
        DOCKPLAN_EXECUTABLE, "serve", "--model", testing::reference_urdf(), "--analysis", analysis_file,
        "--domain", std::to_string(domain), "--transport", "udp"});
  }
  std::string cyclone(const std::string& mode_and_args) const {
    return std::string(CYCLONE_CLIENT) + " " + mode_and_args;
  }
  std::string d() const { return std::to_string(domain); }

  int domain = testing::claim_test_domain();
  solver::KinematicChain chain = testing::reference_chain();
  planner::Analysis analysis = testing::small_analysis(chain);
  std::filesystem::path dir;
  std::string analysis_file;
};

// 100 fresh Cyclone clients, one after another, each sends one request as soon as its request
// writer and reply reader are matched: every first reply arrives, with this client's id, and
// equals what `dockplan plan --json` prints for the same request.
TEST_F(CycloneInteropTest, EveryFreshClientGetsItsFirstReply) {
  auto service = serve();
  constexpr int kClients = 100;
  // The client's own wait for a reply: a lost reply never comes, a late one comes well within it.
  const auto [output, code] =
      run(cyclone("first-replies " + d() + " " + std::to_string(kClients) + " 5000 " +
                  exact(std::numbers::pi) + " 0 0.1 0"));
  ASSERT_EQ(code, 0) << output;
  const auto lines = json_lines(output);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kClients)) << output;

  const auto [plan_text, plan_code] =
      run(std::string(DOCKPLAN_EXECUTABLE) + " plan --heading 180 --pitch 0 --offset 0.1 0 --json --timeout 30 "
                                             "--transport udp --domain " + d() + " 2>&1");
  ASSERT_EQ(plan_code, 0) << plan_text;
  const auto expected = nlohmann::json::parse(plan_text.substr(plan_text.find('{')));
  EXPECT_EQ(expected["status"], "ok");

  int matched = 0, first_replies = 0, within_1s = 0;
  double slowest_ms = 0.0;
  for (const auto& line : lines) {
    matched += line["matched"].get<bool>() ? 1 : 0;
    if (!line["first_reply"].get<bool>()) continue;
    ++first_replies;
    const double ms = line["reply_ms"].get<double>();
    slowest_ms = std::max(slowest_ms, ms);
    within_1s += ms <= 1000.0 ? 1 : 0;
    expect_same(line["reply"], expected, "client " + std::to_string(line["client"].get<int>()));
  }
  EXPECT_EQ(matched, kClients);
  EXPECT_EQ(first_replies, kClients) << output;
  std::printf("first replies: %d of %d fresh Cyclone clients (%d within 1 s, slowest %.1f ms)\n", first_replies,
              kClients, within_1s, slowest_ms);
  RecordProperty("first_replies", first_replies);
  RecordProperty("first_replies_within_1s", within_1s);
}

// Malformed requests from a Cyclone client: each answered (by its id) with BAD_REQUEST and a
// message naming what was wrong.
TEST_F(CycloneInteropTest, MalformedRequestsGetBadRequest) {
  auto service = serve();
  const auto [output, code] = run(cyclone("bad-requests " + d() + " 5000"));
  ASSERT_EQ(code, 0) << output;
  const auto lines = json_lines(output);
  ASSERT_EQ(lines.size(), 4u) << output;
  const std::vector<std::string> named = {"heading_rad", "pitch_rad", "offset_m", "nominal_path"};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_TRUE(lines[i]["reply"].get<bool>()) << lines[i];
    EXPECT_EQ(lines[i]["status"], msg::PlanReply_Constants::BAD_REQUEST) << lines[i];
    EXPECT_NE(lines[i]["message"].get<std::string>().find(named[i]), std::string::npos) << lines[i];
  }
}

// A Cyclone reader of rt/dockplan/docking_status joining after the service published: transient
// local brings it the current status (IDLE, with the analysis's provenance).
TEST_F(CycloneInteropTest, LateJoiningStatusReaderGetsTheCurrentStatus) {
  auto service = serve();
  transport::Participant participant([&] {
    transport::ParticipantOptions o;
    o.domain_id = domain;
    o.transport = transport::LoopbackTransport::kUdp;
    return o;
  }(), "waiter");
  ASSERT_TRUE(transport::PlanClient(participant).wait_for_service(30s));  // the service is up
  const auto [output, code] = run(cyclone("docking-status " + d() + " 10000"));
  ASSERT_EQ(code, 0) << output;
  const auto lines = json_lines(output);
  ASSERT_EQ(lines.size(), 1u) << output;
  ASSERT_TRUE(lines[0]["status"].get<bool>()) << "the late joiner got no docking status";
  EXPECT_EQ(lines[0]["phase"], msg::DockingStatus_Constants::IDLE);
  EXPECT_EQ(lines[0]["model_sha256"], analysis.model_sha256);
}

// A Cyclone reader of rt/dockplan/joint_states, in sensor_msgs/msg/JointState's layout, reads what
// `dockplan bridge` (simulated arm) publishes: the model's joint names, one position each.
TEST_F(CycloneInteropTest, JointStatesReadInTheSensorMsgsLayout) {
  Child bridge({DOCKPLAN_EXECUTABLE, "bridge", "--device", "sim", "--model", testing::reference_urdf(),
                "--domain", d(), "--transport", "udp", "--rate", "100"});
  const auto [output, code] = run(cyclone("joint-states " + d() + " 5 30000"));
  ASSERT_EQ(code, 0) << output;
  const auto lines = json_lines(output);
  ASSERT_EQ(lines.size(), 5u) << output;
  std::vector<std::string> names;
  for (const auto& joint : chain.joints()) names.push_back(joint.name);
  for (const auto& line : lines) {
    EXPECT_EQ(line["name"].get<std::vector<std::string>>(), names) << line;
    EXPECT_EQ(line["position"].size(), names.size()) << line;
  }
}

// A Cyclone reader of rt/dockplan/joint_setpoint reads the controller's setpoints while a docking
// runs (serve with the controller, the mock bridge's joint states, a scripted vehicle, START): the
// model's joint names, one position, velocity and acceleration each, seq increasing.
TEST_F(CycloneInteropTest, JointSetpointsReadWhileDocking) {
  const std::string study = std::string(DOCKPLAN_SOURCE_DIR) + "/models/studies/docking.yaml";
  Child service({DOCKPLAN_EXECUTABLE, "serve", "--study", study, "--domain", d(), "--transport", "udp",
                 "--on-demand-bound-deg", "0"});
  Child bridge({DOCKPLAN_EXECUTABLE, "bridge", "--device", "mock", "--model", testing::reference_urdf(),
                "--domain", d(), "--transport", "udp", "--rate", "100"});
  Child vehicle({DOCKPLAN_EXECUTABLE, "vehicle", "--offset", "0", "0.1", "--start-s", "-30", "--speed", "0.3",
                 "--domain", d(), "--transport", "udp", "--duration", "60"});
  transport::ParticipantOptions o;
  o.domain_id = domain;
  o.transport = transport::LoopbackTransport::kUdp;
  transport::Participant participant(o, "operator");
  transport::CommandClient commands(participant);
  ASSERT_TRUE(commands.wait_for_service(60s));
  transport::CommandResult started;
  // START needs the bridge's joint states to have arrived: ask again until they have.
  for (int attempt = 0; attempt < 100; ++attempt) {
    started = commands.send(msg::CommandRequest_Constants::START, std::numbers::pi, 0.0, 10s);
    if (started.accepted || started.message.find("joint state") == std::string::npos) break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(started.accepted) << started.message;
  const auto [output, code] = run(cyclone("joint-setpoint " + d() + " 5 30000"));
  ASSERT_EQ(code, 0) << output;
  const auto lines = json_lines(output);
  ASSERT_EQ(lines.size(), 5u) << output;
  std::vector<std::string> names;
  for (const auto& joint : chain.joints()) names.push_back(joint.name);
  std::uint64_t last_seq = 0;
  for (const auto& line : lines) {
    EXPECT_EQ(line["names"].get<std::vector<std::string>>(), names) << line;
    EXPECT_EQ(line["position"].size(), names.size()) << line;
    EXPECT_EQ(line["velocity_size"].get<std::size_t>(), names.size()) << line;
    EXPECT_EQ(line["acceleration_size"].get<std::size_t>(), names.size()) << line;
    EXPECT_GT(line["seq"].get<std::uint64_t>(), last_seq) << line;
    last_seq = line["seq"].get<std::uint64_t>();
  }
}

// Round trips of a Cyclone client and of the project's own client over the same transport (UDP
// on 127.0.0.1) against one service, in one run. Printed and recorded, not asserted: the figure
// is the machine's, and the test is about correctness (every request answered).
TEST_F(CycloneInteropTest, RoundTripsBesideTheProjectsClient) {
  auto service = serve();
  transport::ParticipantOptions o;
  o.domain_id = domain;
  o.transport = transport::LoopbackTransport::kUdp;
  transport::Participant participant(o, "own-client");
  transport::PlanClient client(participant);
  ASSERT_TRUE(client.wait_for_service(30s));
  constexpr int kRequests = 2000, kWarmup = 200;
  auto own = [&] {
    std::vector<double> us;
    msg::PlanRequest request;
    msg::PlanReply reply;
    int failed = 0;
    for (int r = 0; r < kWarmup + kRequests; ++r) {
      request.heading_rad(std::numbers::pi);
      request.pitch_rad(0.0);
      const auto t0 = std::chrono::steady_clock::now();
      const bool ok = client.call(request, reply, 5s) == transport::CallStatus::kOk;
      const auto t1 = std::chrono::steady_clock::now();
      failed += ok ? 0 : 1;
      if (ok && r >= kWarmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    EXPECT_EQ(failed, 0);
    std::sort(us.begin(), us.end());
    return us.empty() ? 0.0 : us[us.size() / 2];
  };
  const double own_before = own();
  const auto [output, code] = run(cyclone("round-trips " + d() + " " + std::to_string(kRequests) + " " +
                                          std::to_string(kWarmup) + " " + exact(std::numbers::pi) + " 0"));
  const double own_after = own();
  ASSERT_EQ(code, 0) << output;
  const auto lines = json_lines(output);
  ASSERT_EQ(lines.size(), 1u) << output;
  EXPECT_EQ(lines[0]["failed_requests"], 0);
  EXPECT_EQ(lines[0]["requests"], kRequests);
  const double cyclone_p50 = lines[0]["p50_us"].get<double>();
  const double own_p50 = (own_before + own_after) / 2.0;
  std::printf("round trip p50 over UDP loopback: Cyclone client %.1f us (p99 %.1f us), own client %.1f us "
              "(%.1f before, %.1f after): ratio %.2f\n",
              cyclone_p50, lines[0]["p99_us"].get<double>(), own_p50, own_before, own_after, cyclone_p50 / own_p50);
  RecordProperty("cyclone_p50_us", std::to_string(cyclone_p50));
  RecordProperty("own_p50_us", std::to_string(own_p50));
}

}  // namespace
}  // namespace dockplan
