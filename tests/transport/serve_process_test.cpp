// `dockplan serve` as its own process: round trip, clean shutdown on SIGTERM (its /dev/shm
// segments gone), restart while clients keep asking, a client process killed mid-request, and
// the `plan` and `plan-bench` commands. Processes are bounded in count and time, loopback only,
// and whatever a killed process leaves in /dev/shm is removed here.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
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

#include "dockplan/msg/JointSetpoint.h"
#include "dockplan/msg/JointSetpointPubSubTypes.h"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "dockplan/transport/topic.hpp"
#include "child_process.hpp"
#include "small_analysis.hpp"
#include "test_domain.hpp"

extern char** environ;

namespace dockplan {
namespace {

using namespace std::chrono_literals;
using transport::CallStatus;

using testing::Child;

// The names in /dev/shm that some process maps now.
std::set<std::string> mapped_shm() {
  std::set<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(entry.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) out.insert(line.substr(at + 9));
    }
  }
  return out;
}

std::set<std::string> shm_port_names() {
  std::set<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm")) {
    const std::string name = entry.path().filename().string();
    if (name.find("fastrtps_port") != std::string::npos) out.insert(name);
  }
  return out;
}

class ServeProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ports_before = shm_port_names();
    analysis.model_sha256 = planner::file_sha256(testing::reference_urdf());
    // serve checks both hashes against --model's files.
    analysis.limits_sha256 =
        planner::file_sha256(planner::find_model_files(testing::reference_urdf()).joint_limits);
    dir = std::filesystem::temp_directory_path() /
          ("dockplan-serve-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    analysis_file = (dir / "analysis.json").string();
    std::ofstream out(analysis_file);
    planner::write_analysis_json(analysis, out);
  }
  // Fast DDS 2.9 leaves a port segment behind when its listener stops while another process
  // still sends to it (a service stopped or killed under its clients). Remove the port segments
  // that appeared during this test and that no process maps any more.
  void TearDown() override {
    std::filesystem::remove_all(dir);
    const std::set<std::string> mapped = mapped_shm();
    for (const auto& name : shm_port_names()) {
      std::string port = name;
      if (port.rfind("sem.", 0) == 0) port = port.substr(4);
      for (const char* suffix : {"_mutex", "_el"}) {
        if (port.size() > std::strlen(suffix) && port.ends_with(suffix)) port.resize(port.size() - std::strlen(suffix));
      }
      if (ports_before.count(name) != 0 || mapped.count(port) != 0) continue;
      std::filesystem::remove(std::filesystem::path("/dev/shm") / name);
    }
  }

  std::set<std::string> ports_before;

  std::unique_ptr<Child> serve(const std::string& transport = "shm") {
    return std::make_unique<Child>(std::vector<std::string>{
        DOCKPLAN_EXECUTABLE, "serve", "--model", testing::reference_urdf(), "--analysis",
        analysis_file, "--domain", std::to_string(domain), "--transport", transport});
  }
  transport::ParticipantOptions options() const {
    transport::ParticipantOptions o;
    o.domain_id = domain;
    return o;
  }
  // Runs a dockplan command to completion (bounded by its own --timeout) and returns its output
  // and exit code.
  std::pair<std::string, int> run(const std::string& args) {
    const std::string command = std::string(DOCKPLAN_EXECUTABLE) + " " + args + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    std::string output;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
    const int status = pclose(pipe);
    return {output, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
  }

  int domain = testing::claim_test_domain();
  solver::KinematicChain chain = testing::reference_chain();
  planner::Analysis analysis = testing::small_analysis(chain);
  std::filesystem::path dir;
  std::string analysis_file;
};

// The client asks before the service process is up; the reply equals the in-process lookup;
// SIGTERM ends the service with status 0 and its shared-memory segments gone.
TEST_F(ServeProcessTest, RoundTripAndCleanShutdown) {
  transport::Participant participant(options(), "client");
  transport::PlanClient client(participant);
  auto service = serve();
  const planner::PlanQuery query = testing::query(std::numbers::pi, 0.0, Eigen::Vector2d(0.1, 0.0));
  const transport::PlanResult result = client.plan(query, 30s);
  ASSERT_EQ(result.call, CallStatus::kOk) << transport::to_string(result.call);
  const planner::PlanLookup lookup(analysis, chain);
  const planner::PlanAnswer expected = lookup.answer(query);
  EXPECT_EQ(result.answer.status, planner::PlanStatus::kOk);
  ASSERT_TRUE(result.answer.nominal && result.answer.at_offset);
  EXPECT_EQ(result.answer.nominal->q, expected.nominal->q);
  EXPECT_EQ(result.answer.at_offset->metric_mps, expected.at_offset->metric_mps);
  EXPECT_EQ(result.answer.model_sha256, analysis.model_sha256);

  service->note_segments();  // the ones it created (it also maps ours, to read our requests)
  const std::set<std::string> segments = service->noted_segments();
  EXPECT_FALSE(segments.empty()) << "the service should use shared memory";
  const int status = service->stop(SIGTERM, 10s);
  ASSERT_NE(status, -1) << "serve did not exit within 10 s of SIGTERM";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  for (const auto& path : segments) EXPECT_FALSE(std::filesystem::exists(path)) << path;
}

// A service process is stopped and another started while two clients keep asking: requests in
// the gap fail with a status, none gets a wrong reply, and asking resumes.
TEST_F(ServeProcessTest, RestartWhileClientsKeepAsking) {
  transport::Participant participant(options(), "clients");
  auto service = serve();
  std::atomic<bool> stop{false}, restarted{false};
  std::atomic<int> wrong{0}, ok_after{0};
  std::vector<std::thread> threads;
  std::vector<std::unique_ptr<transport::PlanClient>> clients;
  for (int c = 0; c < 2; ++c) clients.push_back(std::make_unique<transport::PlanClient>(participant));
  for (int c = 0; c < 2; ++c) {
    threads.emplace_back([&, c] {
      msg::PlanRequest request;
      msg::PlanReply reply;
      while (!stop) {
        request.heading_rad(std::numbers::pi);
        request.offset_m({0.1 * c, 0.0});
        if (clients[c]->call(request, reply, 1s) != CallStatus::kOk) continue;
        const bool right = reply.id().client_id() == clients[c]->client_id() &&
                           reply.id().sequence_number() == request.id().sequence_number() &&
                           reply.metric_mps() == testing::small_metric(0, 2 + c, 2);
        if (!right) ++wrong;
        if (right && restarted) ++ok_after;
      }
    });
  }
  ASSERT_TRUE(clients[0]->wait_for_service(30s));
  std::this_thread::sleep_for(300ms);
  EXPECT_NE(service->stop(SIGTERM, 10s), -1);
  service = serve();
  restarted = true;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (ok_after < 100 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  stop = true;
  for (auto& t : threads) t.join();
  EXPECT_GE(ok_after.load(), 100);
  EXPECT_EQ(wrong.load(), 0);
}

// A client process (plan-bench, asking as fast as it can) is killed with SIGKILL mid-request;
// the service keeps answering the others.
TEST_F(ServeProcessTest, ClientKilledMidRequest) {
  transport::Participant participant(options(), "server");
  const planner::PlanLookup lookup(analysis, chain);
  transport::PlanServer server(participant, lookup);
  {
    Child doomed({DOCKPLAN_EXECUTABLE, "plan-bench", "--requests", "100000000", "--warmup", "0",
                  "--domain", std::to_string(domain)});
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (server.service().served() < 200 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(5ms);
    }
    ASSERT_GE(server.service().served(), 200u) << "the client process never got going";
    doomed.note_segments();
  }  // SIGKILL here, mid-request (it asks back to back), and its segments removed
  transport::Participant other_participant(options(), "survivor");
  transport::PlanClient survivor(other_participant);
  for (int r = 0; r < 50; ++r) {
    const transport::PlanResult result = survivor.plan(testing::query(std::numbers::pi, 0.0), 10s);
    ASSERT_EQ(result.call, CallStatus::kOk) << "request " << r;
    EXPECT_EQ(result.answer.status, planner::PlanStatus::kOk);
  }
  EXPECT_EQ(survivor.stray_replies(), 0u);
  EXPECT_EQ(server.service().failed_writes(), 0u);
}

TEST_F(ServeProcessTest, PlanCommandPrintsTheReply) {
  auto service = serve("udp");
  const auto [output, code] =
      run("plan --heading 180 --pitch 0 --offset 0.1 0 --json --timeout 30 --transport udp --domain " +
          std::to_string(domain));
  ASSERT_EQ(code, 0) << output;
  const auto json = nlohmann::json::parse(output);
  EXPECT_EQ(json["status"], "ok");
  EXPECT_EQ(json["study"], "small");
  EXPECT_DOUBLE_EQ(json["at_offset"]["metric_mps"].get<double>(), testing::small_metric(0, 3, 2));
  EXPECT_EQ(json["nominal_pose"]["q"].size(), static_cast<std::size_t>(chain.dof()));
  const auto [bad, bad_code] = run("plan --heading 180 --pitch 95 --timeout 5 --domain " + std::to_string(domain));
  EXPECT_EQ(bad_code, 1) << bad;
  EXPECT_NE(bad.find("--pitch = 95°, outside (-90°, 90°)"), std::string::npos) << bad;
}

// `dockplan plan` for a direction between the study's two (15 deg from each, beyond the 5 deg
// lookup bound, within serve's default 20 deg on-demand bound) is solved on demand, and says so;
// one 25 deg beyond the study is refused, naming the angles and the bound.
TEST_F(ServeProcessTest, PlanCommandSaysSolvedOnDemandOrOutsideTheBound) {
  auto service = serve();
  const std::string domain_flag = " --domain " + std::to_string(domain);
  const auto [text, code] = run("plan --heading 195 --pitch 0 --timeout 60" + domain_flag);
  EXPECT_NE(code, 3) << text;  // ok, or no guaranteed region: either way a plan was made
  EXPECT_NE(text.find("heading 195.00 deg, pitch 0.00 deg (0.00 deg from the request, solved on demand)"),
            std::string::npos)
      << text;
  const auto [json_text, json_code] = run("plan --heading 195.5 --pitch 0 --json --timeout 30" + domain_flag);
  const auto json = nlohmann::json::parse(json_text.substr(json_text.find('{')));
  EXPECT_EQ(json["solved_on_demand"], true) << json_text;
  EXPECT_DOUBLE_EQ(json["heading_deg"].get<double>(), 195.0);  // the cached 195 deg, looked up
  const auto [far, far_code] = run("plan --heading 235 --pitch 0 --timeout 30" + domain_flag);
  EXPECT_EQ(far_code, 3) << far;
  EXPECT_NE(far.find("outside study: heading 235.000 deg, pitch 0.000 deg is 25.000 deg from the nearest"),
            std::string::npos)
      << far;
  EXPECT_NE(far.find("beyond the on-demand bound of 20.000 deg"), std::string::npos) << far;
  const auto [analysed, analysed_code] = run("plan --heading 181 --timeout 30" + domain_flag);
  EXPECT_EQ(analysed_code, 0) << analysed;
  EXPECT_NE(analysed.find("from the request, analysed)"), std::string::npos) << analysed;
}

// The docking status writer's liveliness (AUTOMATIC, 2 s lease): an observer sees the service
// become alive, gets its status as a late joiner, and sees its liveliness lost (the lease ran
// out, not an orderly unmatch) after the service process is SIGKILLed.
TEST_F(ServeProcessTest, DockingStatusLivelinessIsLostWhenTheServiceIsKilled) {
  transport::Participant participant(options(), "observer");
  auto service = serve();
  ASSERT_TRUE(transport::PlanClient(participant).wait_for_service(30s));
  // The observer joins after the service published IDLE: transient local brings it.
  transport::Reader<msg::DockingStatusPubSubType> status(participant, transport::topics::kDockingStatus,
                                                         transport::qos::kStatus);
  using Counts = transport::WriterLiveliness::Counts;
  ASSERT_TRUE(status.liveliness().wait_until([](const Counts& c) { return c.alive == 1; },
                                             std::chrono::steady_clock::now() + 30s));
  msg::DockingStatus sample;
  eprosima::fastdds::dds::SampleInfo info;
  bool got = false;
  for (int k = 0; k < 1000 && !got; ++k) {
    got = status.take(sample, info);
    if (!got) std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(got) << "the late joiner got no docking status";
  EXPECT_EQ(sample.phase(), msg::DockingStatus_Constants::IDLE);
  EXPECT_EQ(status.liveliness().counts().lost, 0u);

  service->note_segments();
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_NE(service->stop(SIGKILL, 10s), -1);
  service->remove_segments();
  ASSERT_TRUE(status.liveliness().wait_until([](const Counts& c) { return c.alive == 0; }, killed + 30s));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  const Counts after = status.liveliness().counts();
  EXPECT_EQ(after.lost, 1u) << "liveliness should be lost by its 2 s lease, not by the participant's "
                               "3 s lease unmatching the writer";
  EXPECT_EQ(after.became_alive, 1u);
  std::printf("liveliness lost %.2f s after SIGKILL (lease 2 s)\n", seconds);
  RecordProperty("liveliness_lost_after_s", std::to_string(seconds));
}

TEST_F(ServeProcessTest, PlanCommandWithoutServiceFailsClearly) {
  const auto [output, code] = run("plan --heading 180 --timeout 0.5 --domain " + std::to_string(domain));
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("no plan service answered within 0.5 s"), std::string::npos) << output;
}

// plan-bench without a service is a "no service" exit like plan's, not a generic error.
TEST_F(ServeProcessTest, PlanBenchWithoutServiceExitsLikePlan) {
  const auto [output, code] = run("plan-bench --timeout 0.2 --requests 5 --domain " + std::to_string(domain));
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("dockplan plan-bench: no plan service answered within 1.0 s"), std::string::npos) << output;
}

TEST_F(ServeProcessTest, PlanBenchReportsItsFigures) {
  const auto [output, code] = run("plan-bench --start-service --model " + testing::reference_urdf() +
                                  " --analysis " + analysis_file +
                                  " --requests 200 --warmup 20 --json --domain " + std::to_string(domain));
  ASSERT_EQ(code, 0) << output;
  const auto json = nlohmann::json::parse(output.substr(output.find('{')));
  EXPECT_EQ(json["requests"], 200);
  EXPECT_EQ(json["transport"], "shm");
  EXPECT_EQ(json["failed_requests"], 0);
  for (const char* key : {"p50_us", "p99_us", "max_us"}) {
    EXPECT_GT(json[key].get<double>(), 0.0) << key;
    EXPECT_GT(json["bare_fastdds"][key].get<double>(), 0.0) << key;
  }
  EXPECT_LE(json["p50_us"].get<double>(), json["p99_us"].get<double>());
  // Only what this run measured: no figure from another machine, no targets.
  EXPECT_FALSE(json.contains("peer_figure")) << output;
  EXPECT_FALSE(json.contains("targets")) << output;
  // One service's progress on stderr: the baseline's ("... (fixed reply) ...") goes to its log.
  EXPECT_EQ(output.find("(fixed reply)"), std::string::npos) << output;
  EXPECT_NE(output.find("dockplan serve: serving"), std::string::npos) << output;
}

// Processes whose command line holds `word` (as one argument).
int processes_with_argument(const std::string& word) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    std::string arg;
    while (std::getline(in, arg, '\0')) {
      if (arg == word) {
        ++n;
        break;
      }
    }
  }
  return n;
}

// Load mode's setpoint timing: a stream written here at 200 Hz is read by plan-bench's monitor
// child (a process of its own), whose figures come back in the JSON; the child is gone after.
TEST_F(ServeProcessTest, PlanBenchTimesTheSetpointStreamInAMonitorProcess) {
  transport::ParticipantOptions options;
  options.domain_id = domain;
  transport::Participant participant(options, "setpoint source");
  transport::Writer<msg::JointSetpointPubSubType> writer(participant, transport::topics::kJointSetpoint,
                                                         transport::qos::kStream);
  std::atomic<bool> stop{false};
  std::thread source([&] {
    msg::JointSetpoint setpoint;
    setpoint.position(std::vector<double>(5, 0.0));
    for (std::uint64_t seq = 1; !stop; ++seq) {
      setpoint.seq(seq);
      writer.write(setpoint);
      std::this_thread::sleep_for(5ms);
    }
  });
  const auto [output, code] = run("plan-bench --start-service --model " + testing::reference_urdf() + " --analysis " +
                                  analysis_file + " --clients 2 --seconds 2 --setpoint-rate 200 --json --domain " +
                                  std::to_string(domain));
  stop = true;
  source.join();
  // Exit 1: load mode counts a reply off its asked grid offset as crossed, and the small test
  // analysis's grid is not the one load mode asks for; only the setpoint figures matter here.
  ASSERT_EQ(code, 1) << output;
  const auto json = nlohmann::json::parse(output.substr(output.find('{')));
  ASSERT_TRUE(json.contains("setpoints")) << output;
  const auto& setpoints = json["setpoints"];
  EXPECT_GT(setpoints["received"].get<int>(), 0) << output;
  EXPECT_LE(setpoints["received"].get<int>(), setpoints["expected"].get<int>() + 2) << output;
  EXPECT_LE(setpoints["sequence_gaps"].get<int>(), setpoints["received"].get<int>()) << output;
  EXPECT_GT(setpoints["period_error_us"]["p50"].get<double>(), 0.0) << output;
  EXPECT_EQ(json["lost"], 0) << output;
  EXPECT_EQ(processes_with_argument("--as-setpoint-monitor"), 0);
}

}  // namespace
}  // namespace dockplan
