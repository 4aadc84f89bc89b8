// DDS-Security end to end: scripts/make-security.sh makes a test CA and the four enclaves (openssl
// at test time, into a temporary folder); the enclave checks name the broken file; a secured
// `dockplan serve` answers a secured `dockplan plan` and nobody else; a participant without
// credentials, or with an enclave that may not, publishes setpoints and commands that never reach
// the bridge or the controller (their counters say so).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "dockplan/hardware/axis_bridge.hpp"
#include "dockplan/hardware/loopback_device.hpp"
#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/planner/docking/docking_controller.hpp"
#include "dockplan/transport/docking_node.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/participant_security.hpp"
#include "dockplan/transport/topic.hpp"
#include "shm_guard.hpp"
#include "small_analysis.hpp"
#include "test_domain.hpp"

namespace dockplan {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Child;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs a shell command; its output and exit code.
std::pair<std::string, int> shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {output, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

class SecurityTest : public ::testing::Test {
 protected:
  // One keystore for the suite: the script runs once (EC keys are quick, but not free).
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("dockplan-security-test-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    const auto [output, code] =
        shell(std::string(DOCKPLAN_SOURCE_DIR) + "/scripts/make-security.sh " + (root_ / "keys").string());
    script_output_ = output;
    script_code_ = code;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    ASSERT_EQ(script_code_, 0) << script_output_;
    work = root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(work);
  }
  void TearDown() override {
    fs::remove_all(work);
    shm.check();
  }

  static fs::path enclaves() { return root_ / "keys" / "enclaves"; }
  static std::string enclave(const std::string& name) { return (enclaves() / name).string(); }
  // A copy of an enclave to break.
  fs::path copy_of(const std::string& name) {
    const fs::path to = work / ("broken-" + name + "-" + std::to_string(++copies));
    fs::copy(enclaves() / name, to, fs::copy_options::recursive);
    return to;
  }
  // The message CheckEnclave throws for dir ("" when it does not throw).
  static std::string check_error(const fs::path& dir) {
    try {
      transport::CheckEnclave(dir.string());
    } catch (const transport::TransportError& e) {
      return e.what();
    }
    return "";
  }
  transport::ParticipantOptions secured(const std::string& name) const {
    transport::ParticipantOptions o;
    o.domain_id = domain;
    o.security_dir = enclave(name);
    return o;
  }
  transport::ParticipantOptions plain() const {
    transport::ParticipantOptions o;
    o.domain_id = domain;
    return o;
  }

  int domain = testing::claim_test_domain();
  int copies = 0;
  fs::path work;
  testing::ShmGuard shm;

 private:
  static inline fs::path root_;
  static inline std::string script_output_;
  static inline int script_code_ = -1;
};

TEST_F(SecurityTest, ScriptMakesAnSros2KeystoreWhoseEnclavesPassTheChecks) {
  for (const char* name : {"planner", "bridge", "operator", "vehicle"}) {
    for (const char* file : {"identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem",
                             "governance.p7s", "permissions.p7s"}) {
      EXPECT_TRUE(fs::is_regular_file(enclaves() / name / file)) << name << "/" << file;
    }
    EXPECT_EQ(check_error(enclaves() / name), "") << name;
  }
  EXPECT_TRUE(fs::is_regular_file(enclaves() / "governance.xml"));
  EXPECT_TRUE(fs::is_regular_file(enclaves().parent_path() / "public" / "identity_ca.cert.pem"));
  // The grants say what each may do; the planner alone may publish setpoints.
  EXPECT_NE(slurp(enclaves() / "planner" / "permissions.xml").find("rt/dockplan/joint_setpoint"), std::string::npos);
  const std::string operator_grant = slurp(enclaves() / "operator" / "permissions.xml");
  const auto publish = operator_grant.substr(operator_grant.find("<publish>"),
                                             operator_grant.find("</publish>") - operator_grant.find("<publish>"));
  EXPECT_EQ(publish.find("joint_setpoint"), std::string::npos) << publish;
  EXPECT_NE(publish.find("rq/dockplan/commandRequest"), std::string::npos) << publish;
  // A second run into the same folder refuses instead of mixing two CAs.
  const auto [again, code] =
      shell(std::string(DOCKPLAN_SOURCE_DIR) + "/scripts/make-security.sh " + enclaves().parent_path().string());
  EXPECT_NE(code, 0);
  EXPECT_NE(again.find("already holds enclaves"), std::string::npos) << again;
}

TEST_F(SecurityTest, ResolveTakesAnEnclaveOrTheRoleInAKeystore) {
  EXPECT_EQ(transport::ResolveEnclave(enclaves().string(), "bridge"), enclave("bridge"));
  EXPECT_EQ(transport::ResolveEnclave(enclave("operator"), "planner"), enclave("operator"));
  try {
    transport::ResolveEnclave(enclaves().parent_path().string(), "planner");
    ADD_FAILURE() << "the keystore root is no enclave";
  } catch (const transport::TransportError& e) {
    EXPECT_NE(std::string(e.what()).find((enclaves().parent_path() / "planner" / "cert.pem").string()),
              std::string::npos) << e.what();
  }
  transport::ParticipantOptions keystore = plain();
  keystore.security_dir = enclaves().string();
  EXPECT_EQ(transport::ForEnclave(keystore, "vehicle").security_dir, enclave("vehicle"));
  EXPECT_EQ(transport::ForEnclave(plain(), "vehicle").security_dir, "");
}

TEST_F(SecurityTest, ABrokenEnclaveIsNamedByFile) {
  {
    const fs::path dir = copy_of("planner");
    fs::remove(dir / "key.pem");
    const std::string error = check_error(dir);
    EXPECT_NE(error.find((fs::absolute(dir) / "key.pem").string()), std::string::npos) << error;
    EXPECT_NE(error.find("missing"), std::string::npos) << error;
    // The factory says the same before Fast DDS sees the files.
    transport::ParticipantOptions o = plain();
    o.security_dir = dir.string();
    try {
      transport::Participant p(o, "broken");
      ADD_FAILURE() << "a participant without key.pem was created";
    } catch (const transport::TransportError& e) {
      EXPECT_NE(std::string(e.what()).find("key.pem"), std::string::npos) << e.what();
    }
  }
  {
    const fs::path dir = copy_of("planner");
    fs::copy_file(enclaves() / "operator" / "key.pem", dir / "key.pem", fs::copy_options::overwrite_existing);
    const std::string error = check_error(dir);
    EXPECT_NE(error.find("key.pem' is not the key of"), std::string::npos) << error;
  }
  {
    // The bridge's grant with the planner's certificate: its subject is not granted anything.
    const fs::path dir = copy_of("planner");
    fs::copy_file(enclaves() / "bridge" / "permissions.p7s", dir / "permissions.p7s",
                  fs::copy_options::overwrite_existing);
    const std::string error = check_error(dir);
    EXPECT_NE(error.find("has no grant for the subject"), std::string::npos) << error;
    EXPECT_NE(error.find("CN=dockplan planner"), std::string::npos) << error;
  }
  {
    // The operator widens its own grant: the signature no longer holds.
    const fs::path dir = copy_of("operator");
    std::string p7s = slurp(dir / "permissions.p7s");
    const std::string from = "<topic>rq/dockplan/planRequest</topic>";
    ASSERT_NE(p7s.find(from), std::string::npos);
    p7s.replace(p7s.find(from), from.size(), "<topic>rt/dockplan/*</topic>");
    std::ofstream(dir / "permissions.p7s", std::ios::binary | std::ios::trunc) << p7s;
    const std::string error = check_error(dir);
    EXPECT_NE(error.find("permissions.p7s' is not signed by the permissions CA"), std::string::npos) << error;
  }
  {
    const fs::path dir = copy_of("vehicle");
    fs::copy_file(dir / "permissions.xml", dir / "permissions.p7s", fs::copy_options::overwrite_existing);
    const std::string error = check_error(dir);
    EXPECT_NE(error.find("permissions.p7s' is not an S/MIME signed file"), std::string::npos) << error;
  }
  {
    const fs::path dir = copy_of("bridge");
    std::ofstream(dir / "cert.pem", std::ios::trunc) << "not a certificate\n";
    const std::string error = check_error(dir);
    EXPECT_NE(error.find("cert.pem' is not a PEM certificate"), std::string::npos) << error;
  }
}

// serve with the keystore's enclaves folder (it takes `planner`), plan with `operator`: the plan
// is answered. plan without credentials finds no service.
TEST_F(SecurityTest, SecuredServeAnswersASecuredPlanOnly) {
  const solver::KinematicChain chain = testing::reference_chain();
  planner::Analysis analysis = testing::small_analysis(chain);
  analysis.model_sha256 = planner::file_sha256(testing::reference_urdf());
  analysis.limits_sha256 = planner::file_sha256(planner::find_model_files(testing::reference_urdf()).joint_limits);
  const std::string analysis_file = (work / "analysis.json").string();
  {
    std::ofstream out(analysis_file);
    planner::write_analysis_json(analysis, out);
  }
  const std::string d = std::to_string(domain);
  auto serve = std::make_unique<Child>(std::vector<std::string>{
      DOCKPLAN_EXECUTABLE, "serve", "--model", testing::reference_urdf(), "--analysis", analysis_file,
      "--domain", d, "--security", enclaves().string()});
  const std::string plan = std::string(DOCKPLAN_EXECUTABLE) + " plan --heading 180 --pitch 0 --offset 0.1 0 --json --domain " + d;
  const auto [output, code] = shell(plan + " --timeout 60 --security " + enclave("operator"));
  ASSERT_EQ(code, 0) << output;
  const auto json = nlohmann::json::parse(output.substr(output.find('{')));
  EXPECT_EQ(json["status"], "ok");
  EXPECT_DOUBLE_EQ(json["at_offset"]["metric_mps"].get<double>(), testing::small_metric(0, 3, 2));

  const auto [refused, refused_code] = shell(plan + " --timeout 4");
  EXPECT_EQ(refused_code, 2) << refused;
  EXPECT_NE(refused.find("no plan service answered"), std::string::npos) << refused;

  // An enclave folder with a file missing: the command names it and exits 1 before any DDS.
  const fs::path broken = copy_of("operator");
  fs::remove(broken / "permissions.p7s");
  const auto [missing, missing_code] = shell(plan + " --timeout 4 --security " + broken.string());
  EXPECT_EQ(missing_code, 1) << missing;
  EXPECT_NE(missing.find((fs::absolute(broken) / "permissions.p7s").string()), std::string::npos) << missing;

  serve->note_segments();
  shm.watch(*serve);
  EXPECT_NE(serve->stop(SIGTERM, 20s), -1);
}

// The bridge (enclave `bridge`) and the controller's node (enclave `planner`) in this process. A
// participant without credentials writes setpoints and sends commands for seconds; the operator
// enclave may not create a setpoint writer, the vehicle enclave no command client. The bridge's
// and the node's counters stay where they were, while the planner's setpoints and the operator's
// command (the controls) do arrive.
TEST_F(SecurityTest, IntrudersReachNeitherTheBridgeNorTheController) {
  const solver::KinematicChain chain = testing::reference_chain();
  const planner::Analysis analysis = testing::small_analysis(chain);
  std::vector<std::string> names;
  for (const auto& joint : chain.joints()) names.push_back(joint.name);

  transport::Participant bridge_participant(secured("bridge"), "secured bridge");
  hardware::LoopbackDevice arm(hardware::ArmAxes(chain));
  hardware::ArmBridge bridge(bridge_participant, arm);
  ASSERT_TRUE(bridge.start(0.0).ok());

  transport::Participant planner_participant(secured("planner"), "secured planner");
  planner::docking::DockingController controller(chain, analysis, nullptr, {});
  transport::DockingNodeOptions node_options;
  node_options.drive_clock_externally = true;
  transport::DockingNode node(planner_participant, controller, node_options, analysis.model_sha256);

  msg::JointSetpoint sp;
  sp.names(names);
  sp.position(std::vector<double>(names.size(), 0.0));
  sp.velocity(std::vector<double>(names.size(), 0.0));
  sp.acceleration(std::vector<double>(names.size(), 0.0));

  // Controls: the planner's setpoints and the operator's commands arrive.
  {
    transport::Writer<msg::JointSetpointPubSubType> planner_setpoints(planner_participant, transport::topics::kJointSetpoint,
                                                                      transport::qos::kStream);
    transport::Participant operator_participant(secured("operator"), "secured operator");
    transport::CommandClient client(operator_participant);
    ASSERT_TRUE(client.wait_for_service(30s)) << "the operator never matched the secured command service";
    const auto reply = client.send(msg::CommandRequest_Constants::ABORT, 0.0, 0.0, 10s);
    ASSERT_EQ(reply.call, transport::CallStatus::kOk) << transport::to_string(reply.call);
    EXPECT_NE(reply.message.find("refused: ABORT while IDLE"), std::string::npos) << reply.message;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    for (std::uint64_t seq = 1; bridge.counters().received == 0 && std::chrono::steady_clock::now() < deadline; ++seq) {
      sp.seq(seq);
      planner_setpoints.write(sp);
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_GT(bridge.counters().received, 0u) << "the planner's setpoints never reached the secured bridge";
  }
  const auto received = bridge.counters().received;
  const auto commands = node.counters().commands;
  EXPECT_EQ(commands, 1u);

  // No credentials: it may create its endpoints, but no secured participant talks to it.
  {
    transport::Participant intruder(plain(), "intruder");
    transport::Writer<msg::JointSetpointPubSubType> setpoints(intruder, transport::topics::kJointSetpoint,
                                                              transport::qos::kStream);
    transport::CommandClient client(intruder);
    const auto until = std::chrono::steady_clock::now() + 4s;  // several announcement periods
    for (std::uint64_t seq = 1000; std::chrono::steady_clock::now() < until; ++seq) {
      sp.seq(seq);
      setpoints.write(sp);
      std::this_thread::sleep_for(10ms);
    }
    const auto start = client.send(msg::CommandRequest_Constants::RESET, 0.0, 0.0, 2s);
    EXPECT_NE(start.call, transport::CallStatus::kOk);
    EXPECT_EQ(setpoints.matched().count(), 0u);
  }
  // The operator's enclave may not publish setpoints, the vehicle's may not send commands: Fast
  // DDS refuses the endpoints, and the message says which enclave.
  {
    transport::Participant operator_participant(secured("operator"), "operator as intruder");
    try {
      transport::Writer<msg::JointSetpointPubSubType> setpoints(operator_participant, transport::topics::kJointSetpoint,
                                                                transport::qos::kStream);
      ADD_FAILURE() << "the operator enclave created a setpoint writer";
    } catch (const transport::TransportError& e) {
      EXPECT_NE(std::string(e.what()).find("may not publish"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("operator"), std::string::npos) << e.what();
    }
    transport::Participant vehicle_participant(secured("vehicle"), "vehicle as intruder");
    EXPECT_THROW(transport::CommandClient client(vehicle_participant), transport::TransportError);
  }
  EXPECT_EQ(bridge.counters().received, received);
  EXPECT_EQ(node.counters().commands, commands);
  EXPECT_TRUE(bridge.stop().ok());
}

}  // namespace
}  // namespace dockplan
