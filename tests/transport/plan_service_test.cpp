// The plan service and its client over real Fast DDS participants on the loopback profile, all in
// this process (separate participants, as separate programs would have).

#include "dockplan/transport/plan_service.hpp"

#include <atomic>
#include <cmath>
#include <memory>
#include <numbers>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include "dockplan/transport/participant.hpp"
#include "small_analysis.hpp"
#include "test_domain.hpp"

namespace dockplan {
namespace {

using namespace std::chrono_literals;
using transport::CallStatus;

constexpr double kDeg = std::numbers::pi / 180.0;

transport::ParticipantOptions test_options() {
  transport::ParticipantOptions options;
  options.domain_id = testing::claim_test_domain();
  return options;
}

class PlanServiceTest : public ::testing::Test {
 protected:
  std::unique_ptr<transport::Participant> participant(const std::string& name) {
    return std::make_unique<transport::Participant>(test_options(), name);
  }

  solver::KinematicChain chain = testing::reference_chain();
  planner::Analysis analysis = testing::small_analysis(chain);
  planner::PlanLookup lookup{analysis, chain};
};

TEST_F(PlanServiceTest, ReplyEqualsTheLookup) {
  auto server_participant = participant("server");
  transport::PlanServer server(*server_participant, lookup);
  auto client_participant = participant("client");
  transport::PlanClient client(*client_participant);
  const planner::PlanQuery query = testing::query(181 * kDeg, 0.0, Eigen::Vector2d(0.1, -0.1));
  const transport::PlanResult result = client.plan(query, 10s);
  ASSERT_EQ(result.call, CallStatus::kOk) << transport::to_string(result.call);
  const planner::PlanAnswer expected = lookup.answer(query);
  EXPECT_EQ(result.answer.status, planner::PlanStatus::kOk);
  EXPECT_EQ(result.answer.heading_rad, expected.heading_rad);
  EXPECT_EQ(result.answer.direction_error_rad, expected.direction_error_rad);
  ASSERT_TRUE(result.answer.nominal && result.answer.at_offset);
  EXPECT_EQ(result.answer.nominal->q, expected.nominal->q);
  EXPECT_EQ(result.answer.at_offset->metric_mps, expected.at_offset->metric_mps);
  EXPECT_EQ(result.answer.model_sha256, analysis.model_sha256);
  EXPECT_EQ(result.sequence, 1u);
  EXPECT_EQ(server.service().served(), 1u);
  EXPECT_EQ(client.stray_replies(), 0u);
}

TEST_F(PlanServiceTest, UdpOnlyClientIsServed) {
  auto server_participant = participant("server");
  transport::PlanServer server(*server_participant, lookup);
  transport::ParticipantOptions udp = test_options();
  udp.transport = transport::LoopbackTransport::kUdp;
  transport::Participant client_participant(udp, "udp-client");
  transport::PlanClient client(client_participant);
  const transport::PlanResult result = client.plan(testing::query(std::numbers::pi, 0.0), 10s);
  ASSERT_EQ(result.call, CallStatus::kOk);
  EXPECT_EQ(result.answer.status, planner::PlanStatus::kOk);
}

TEST_F(PlanServiceTest, ClientStartedBeforeTheServiceIsAnswered) {
  auto client_participant = participant("early-client");
  transport::PlanClient client(*client_participant);
  transport::PlanResult result;
  std::thread asking([&] { result = client.plan(testing::query(std::numbers::pi, 0.0), 20s); });
  std::this_thread::sleep_for(500ms);
  auto server_participant = participant("late-server");
  transport::PlanServer server(*server_participant, lookup);
  asking.join();
  ASSERT_EQ(result.call, CallStatus::kOk) << transport::to_string(result.call);
  EXPECT_EQ(result.answer.status, planner::PlanStatus::kOk);
}

TEST_F(PlanServiceTest, NoServiceIsReportedAfterTheTimeout) {
  auto client_participant = participant("lonely-client");
  transport::PlanClient client(*client_participant);
  const transport::PlanResult result = client.plan(testing::query(std::numbers::pi, 0.0), 300ms);
  EXPECT_EQ(result.call, CallStatus::kNoService);
}

TEST_F(PlanServiceTest, MalformedRequestsGetErrorRepliesAndServiceKeepsServing) {
  auto server_participant = participant("server");
  transport::PlanServer server(*server_participant, lookup);
  auto client_participant = participant("client");
  transport::PlanClient client(*client_participant);
  const auto ask = [&](msg::PlanRequest request) {
    msg::PlanReply reply;
    EXPECT_EQ(client.call(request, reply, 10s), CallStatus::kOk);
    EXPECT_EQ(reply.id().sequence_number(), request.id().sequence_number());
    return reply;
  };
  msg::PlanRequest nan_heading;
  nan_heading.heading_rad(std::nan(""));
  msg::PlanRequest steep;
  steep.heading_rad(3.0);
  steep.pitch_rad(2.0);
  msg::PlanRequest three_offsets;
  three_offsets.heading_rad(3.0);
  three_offsets.offset_m({0.0, 0.0, 0.0});
  msg::PlanRequest bad_nominal;
  bad_nominal.heading_rad(3.0);
  bad_nominal.nominal_path(5);
  const std::vector<std::pair<msg::PlanRequest, std::string>> cases{
      {nan_heading, "heading_rad = nan"},
      {steep, "pitch_rad = 2"},
      {three_offsets, "offset_m has 3 values"},
      {bad_nominal, "nominal_path = 5"}};
  for (const auto& [request, field] : cases) {
    const msg::PlanReply reply = ask(request);
    EXPECT_EQ(reply.status(), msg::PlanReply_Constants::BAD_REQUEST);
    EXPECT_NE(reply.message().find(field), std::string::npos) << reply.message();
  }
  msg::PlanRequest good;
  good.heading_rad(std::numbers::pi);
  EXPECT_EQ(ask(good).status(), msg::PlanReply_Constants::OK);
  EXPECT_EQ(server.service().served(), 5u);
}

// Fast DDS's intraprocess delivery can starve a late-matched reader for good (see participant.cpp):
// participants of one process talk through the transports, as separate programs do.
TEST_F(PlanServiceTest, ParticipantsOfOneProcessTalkThroughTheTransports) {
  auto one = participant("one");
  EXPECT_EQ(eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings().intraprocess_delivery,
            eprosima::fastrtps::INTRAPROCESS_OFF);
}

// 4 clients, each its own participant and thread, 250 requests each with distinct offsets: every
// request must be answered exactly once, with its own id and the answer to its own offset.
TEST_F(PlanServiceTest, ConcurrentClientsEachGetTheirOwnReplies) {
  auto server_participant = participant("server");
  transport::PlanServer server(*server_participant, lookup);
  constexpr int kClients = 4;
  constexpr int kRequests = 250;
  std::vector<std::unique_ptr<transport::Participant>> participants;
  std::vector<std::unique_ptr<transport::PlanClient>> clients;
  for (int c = 0; c < kClients; ++c) {
    participants.push_back(participant("client-" + std::to_string(c)));
    clients.push_back(std::make_unique<transport::PlanClient>(*participants.back()));
  }
  std::atomic<int> answered{0}, wrong{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      msg::PlanRequest request;
      msg::PlanReply reply;
      for (int r = 0; r < kRequests; ++r) {
        // Offsets cycle over the 25 grid paths; client c on heading 180° + c·0.5° (all answered
        // from the 180° direction, each with its own direction error).
        const int i = r % 5, j = (r / 5 + c) % 5;
        request.heading_rad((180.0 + 0.5 * c) * kDeg);
        request.pitch_rad(0.0);
        request.offset_m({-0.2 + 0.1 * i, -0.2 + 0.1 * j});
        if (clients[c]->call(request, reply, 10s) != CallStatus::kOk) {
          ++wrong;
          continue;
        }
        const bool right = reply.id().client_id() == clients[c]->client_id() &&
                           reply.id().sequence_number() == static_cast<std::uint64_t>(r + 1) &&
                           std::abs(reply.offset_path_u_m() - (-0.2 + 0.1 * i)) < 1e-9 &&
                           std::abs(reply.offset_path_v_m() - (-0.2 + 0.1 * j)) < 1e-9 &&
                           reply.metric_mps() == testing::small_metric(0, i, j) &&
                           std::abs(reply.direction_error_rad() - 0.5 * c * kDeg) < 1e-9;
        right ? ++answered : ++wrong;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(answered.load(), kClients * kRequests);
  EXPECT_EQ(wrong.load(), 0);
  for (const auto& client : clients) EXPECT_EQ(client->stray_replies(), 0u);
  EXPECT_EQ(server.service().served(), static_cast<std::uint64_t>(kClients * kRequests));
  EXPECT_EQ(server.service().failed_writes(), 0u);
}

// Clients of one participant share its reply reader; each still gets only its own replies, a
// client that goes away leaves the others served, and an id cannot be taken twice.
TEST_F(PlanServiceTest, ClientsOfOneParticipantShareTheirReplyReader) {
  auto server_participant = participant("server");
  transport::PlanServer server(*server_participant, lookup);
  auto client_participant = participant("clients");
  auto first = std::make_unique<transport::PlanClient>(*client_participant, 11);
  transport::PlanClient second(*client_participant, 12);
  EXPECT_THROW(transport::PlanClient(*client_participant, 12), transport::TransportError);
  ASSERT_TRUE(first->wait_for_service(10s));
  ASSERT_TRUE(second.wait_for_service(10s));
  auto ask = [](transport::PlanClient& client, double u) {
    msg::PlanRequest request;
    request.heading_rad(std::numbers::pi);
    request.offset_m({u, 0.0});
    msg::PlanReply reply;
    EXPECT_EQ(client.call(request, reply, 10s), CallStatus::kOk);
    EXPECT_EQ(reply.id().client_id(), client.client_id());
    return reply.offset_path_u_m();
  };
  EXPECT_NEAR(ask(*first, -0.1), -0.1, 1e-9);
  EXPECT_NEAR(ask(second, 0.1), 0.1, 1e-9);
  first.reset();
  EXPECT_NEAR(ask(second, 0.2), 0.2, 1e-9);
  EXPECT_EQ(second.stray_replies(), 0u);
}

// 8 threads share one PlanClient (one reply reader), each asking for its own grid path: each
// caller is woken by its own reply only, and gets the answer to its own offset every time.
TEST_F(PlanServiceTest, ThreadsSharingOneClientEachGetTheirOwnReplies) {
  auto server_participant = participant("server");
  transport::PlanServer server(*server_participant, lookup);
  auto client_participant = participant("client");
  transport::PlanClient client(*client_participant);
  constexpr int kThreads = 8;
  constexpr int kRequests = 200;
  std::atomic<int> answered{0}, wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const int i = t % 5, j = t / 5;
      msg::PlanRequest request;
      msg::PlanReply reply;
      for (int r = 0; r < kRequests; ++r) {
        request.heading_rad(std::numbers::pi);
        request.pitch_rad(0.0);
        request.offset_m({-0.2 + 0.1 * i, -0.2 + 0.1 * j});
        if (client.call(request, reply, 10s) != CallStatus::kOk) {
          ++wrong;
          continue;
        }
        const bool right = reply.id().client_id() == client.client_id() &&
                           reply.id().sequence_number() == request.id().sequence_number() &&
                           std::abs(reply.offset_path_u_m() - (-0.2 + 0.1 * i)) < 1e-9 &&
                           std::abs(reply.offset_path_v_m() - (-0.2 + 0.1 * j)) < 1e-9;
        right ? ++answered : ++wrong;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(answered.load(), kThreads * kRequests);
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(client.stray_replies(), 0u);
  EXPECT_EQ(server.service().served(), static_cast<std::uint64_t>(kThreads * kRequests));
}

TEST_F(PlanServiceTest, LateJoinerGetsTheDockingStatus) {
  auto server_participant = participant("server");
  transport::PlanServer server(*server_participant, lookup);
  ASSERT_TRUE(server.publish_status(msg::DockingStatus_Constants::IDLE, "still serving"));
  auto observer_participant = participant("observer");
  transport::Reader<msg::DockingStatusPubSubType> status(
      *observer_participant, transport::topics::kDockingStatus, transport::qos::kStatus);
  msg::DockingStatus sample;
  eprosima::fastdds::dds::SampleInfo info;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  bool got = false;
  while (!got && std::chrono::steady_clock::now() < deadline) {
    got = status.take(sample, info);
    if (!got) std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(sample.phase(), msg::DockingStatus_Constants::IDLE);
  EXPECT_EQ(sample.reason(), "still serving");  // keep last 1: only the newest
  EXPECT_EQ(sample.model_sha256(), analysis.model_sha256);
}

// The docking status writer's liveliness seen by an observer: alive while the server exists;
// when the server is destroyed in an orderly way its writer is no longer alive, but its lease
// did not run out (lost stays 0; a killed process is ServeProcessTest's).
TEST_F(PlanServiceTest, DockingStatusLivelinessFollowsTheServer) {
  auto observer_participant = participant("observer");
  transport::Reader<msg::DockingStatusPubSubType> status(
      *observer_participant, transport::topics::kDockingStatus, transport::qos::kStatus);
  using Counts = transport::WriterLiveliness::Counts;
  auto server_participant = participant("server");
  auto server = std::make_unique<transport::PlanServer>(*server_participant, lookup);
  ASSERT_TRUE(status.liveliness().wait_until([](const Counts& c) { return c.alive == 1; },
                                             std::chrono::steady_clock::now() + 10s));
  server.reset();
  server_participant.reset();
  ASSERT_TRUE(status.liveliness().wait_until([](const Counts& c) { return c.alive == 0; },
                                             std::chrono::steady_clock::now() + 10s));
  const Counts after = status.liveliness().counts();
  EXPECT_EQ(after.lost, 0u);
  EXPECT_EQ(after.not_alive, 0);
  EXPECT_EQ(after.became_alive, 1u);
}

// The service goes away and comes back (new participant) while a client keeps asking: requests
// during the gap fail with a status, never with a wrong reply, and asking resumes afterwards.
TEST_F(PlanServiceTest, ServiceRestartWhileClientKeepsAsking) {
  auto client_participant = participant("client");
  transport::PlanClient client(*client_participant);
  auto server_participant = participant("server-1");
  auto server = std::make_unique<transport::PlanServer>(*server_participant, lookup);
  std::atomic<bool> stop{false};
  std::atomic<int> ok{0}, failed{0}, wrong{0}, ok_after_restart{0};
  std::atomic<bool> restarted{false};
  std::thread asking([&] {
    msg::PlanRequest request;
    msg::PlanReply reply;
    while (!stop) {
      request.heading_rad(std::numbers::pi);
      request.offset_m({0.1, 0.0});
      const CallStatus status = client.call(request, reply, 1s);
      if (status != CallStatus::kOk) {
        ++failed;
        continue;
      }
      const bool right = reply.id().sequence_number() == request.id().sequence_number() &&
                         reply.metric_mps() == testing::small_metric(0, 3, 2);
      right ? ++ok : ++wrong;
      if (restarted) ++ok_after_restart;
    }
  });
  std::this_thread::sleep_for(300ms);
  server.reset();
  server_participant.reset();
  std::this_thread::sleep_for(300ms);
  server_participant = participant("server-2");
  server = std::make_unique<transport::PlanServer>(*server_participant, lookup);
  restarted = true;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (ok_after_restart < 50 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  stop = true;
  asking.join();
  EXPECT_GE(ok_after_restart.load(), 50);
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_GT(ok.load(), 0);
}

TEST(ParticipantOptions, BadValuesNameTheField) {
  transport::ParticipantOptions options;
  options.domain_id = 300;
  EXPECT_THROW(
      {
        try {
          transport::Participant participant(options, "bad");
        } catch (const transport::TransportError& e) {
          EXPECT_NE(std::string(e.what()).find("domain: 300"), std::string::npos);
          throw;
        }
      },
      transport::TransportError);
  options.domain_id = 0;
  options.profile_file = "/nonexistent/profile.xml";
  EXPECT_THROW(transport::Validate(options), transport::TransportError);
  EXPECT_THROW(transport::ParseLoopbackTransport("tcp"), transport::TransportError);
}

}  // namespace
}  // namespace dockplan

namespace dockplan {
namespace {

// The shipped vehicle-LAN example loads and says what its comments say (no participant is
// created from it: it would talk to the LAN).
TEST(VehicleLanProfile, LoadsWithoutBuiltinTransportsOrMulticast) {
  transport::ParticipantOptions options;
  options.profile_file = std::string(DOCKPLAN_SOURCE_DIR) + "/models/dds/vehicle_lan.xml";
  const auto qos = transport::ProfileParticipantQos(options);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);
  EXPECT_EQ(qos.wire_protocol().builtin.initialPeersList.size(), 2u);
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 3);
  EXPECT_TRUE(qos.wire_protocol().builtin.avoid_builtin_multicast);
  options.profile_name = "no_such_profile";
  EXPECT_THROW(transport::ProfileParticipantQos(options), transport::TransportError);
}

}  // namespace
}  // namespace dockplan
