// The plan service with on-demand solving, over real loopback participants: a direction outside
// the study is solved (its reply equals an analysis of that direction), then served from the
// cache; beyond the bound the reply is OUTSIDE_STUDY; while a solve runs the service answers
// other requests.

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/on_demand_planner.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"
#include "small_analysis.hpp"
#include "test_domain.hpp"

namespace dockplan {
namespace {

using namespace std::chrono_literals;
using transport::CallStatus;
constexpr double kDeg = std::numbers::pi / 180.0;

planner::Study one_direction_study(double heading_deg) {
  return planner::parse_study("name: small-real\ndirections: {heading_deg: [" + std::to_string(heading_deg) +
                                  R"(], pitch_deg: [0]}
grid: {extent_m: 0.4, step_m: 0.1}
d_th_m: 0.15
v_th_mps: 0.15
)",
                              "small-real.yaml");
}

transport::ParticipantOptions test_options() {
  transport::ParticipantOptions options;
  options.domain_id = testing::claim_test_domain();
  return options;
}

// Holds the solver thread at the start of a solve until opened.
struct Gate {
  std::mutex mutex;
  std::condition_variable changed;
  bool entered = false, open = false;
  void hold(std::string_view line) {
    if (line.find(": started") == std::string_view::npos) return;
    std::unique_lock lock(mutex);
    entered = true;
    changed.notify_all();
    changed.wait(lock, [&] { return open; });
  }
  bool wait_entered() {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, 60s, [&] { return entered; });
  }
  void release() {
    std::lock_guard lock(mutex);
    open = true;
    changed.notify_all();
  }
};

class OnDemandServiceTest : public ::testing::Test {
 protected:
  std::unique_ptr<transport::PlanServer> server(transport::Participant& participant, double bound_deg,
                                                Gate* gate = nullptr, int max_pending = 4) {
    planner::OnDemandOptions options;
    options.bound_rad = bound_deg * kDeg;
    options.max_pending_directions = max_pending;
    if (gate) options.log = [gate](std::string_view line) { gate->hold(line); };
    return std::make_unique<transport::PlanServer>(
        participant, std::make_unique<planner::OnDemandPlanner>(analysis, chain, nullptr,
                                                                planner::PlanLookupOptions{}, options));
  }

  solver::KinematicChain chain = testing::reference_chain();
  planner::Analysis analysis = [this] {
    planner::Analysis a = planner::analyze(chain, nullptr, one_direction_study(180.0));
    a.model_sha256 = std::string(64, 'e');
    return a;
  }();
  transport::Participant server_participant{test_options(), "server"};
  transport::Participant client_participant{test_options(), "client"};
};

TEST_F(OnDemandServiceTest, OutsideTheStudySolvedThenCachedBeyondTheBoundRefused) {
  auto plan_server = server(server_participant, 30.0);
  transport::PlanClient client(client_participant);
  const planner::PlanQuery query = testing::query(205.0 * kDeg, 0.0, Eigen::Vector2d(0.0, 0.1));
  const transport::PlanResult solved = client.plan(query, 60s);
  ASSERT_EQ(solved.call, CallStatus::kOk) << transport::to_string(solved.call);
  ASSERT_NE(solved.answer.status, planner::PlanStatus::kOutsideStudy) << solved.answer.message;
  EXPECT_TRUE(solved.answer.solved_on_demand);
  EXPECT_NEAR(solved.answer.heading_rad, 205.0 * kDeg, 1e-12);

  planner::Analysis expected_analysis = planner::analyze(chain, nullptr, one_direction_study(205.0));
  expected_analysis.model_sha256 = analysis.model_sha256;
  const planner::PlanLookup expected_lookup(expected_analysis, chain);
  const planner::PlanAnswer expected = expected_lookup.answer(query);
  EXPECT_EQ(solved.answer.status, expected.status);
  EXPECT_EQ(solved.answer.heading_rad, expected.heading_rad);
  ASSERT_EQ(solved.answer.nominal.has_value(), expected.nominal.has_value());
  if (expected.nominal) {
    EXPECT_EQ(solved.answer.nominal->q, expected.nominal->q);
  }
  ASSERT_EQ(solved.answer.inscribed.has_value(), expected.inscribed.has_value());
  if (expected.inscribed) {
    EXPECT_EQ(solved.answer.inscribed->u_m, expected.inscribed->u_m);
  }
  ASSERT_TRUE(solved.answer.at_offset && expected.at_offset);
  EXPECT_EQ(solved.answer.at_offset->metric_mps, expected.at_offset->metric_mps);
  EXPECT_EQ(plan_server->service().deferred(), 1u);

  // Again: from the cache, answered at once (not deferred), the same plan.
  const transport::PlanResult cached = client.plan(query, 10s);
  ASSERT_EQ(cached.call, CallStatus::kOk);
  EXPECT_TRUE(cached.answer.solved_on_demand);
  ASSERT_EQ(cached.answer.nominal.has_value(), expected.nominal.has_value());
  if (expected.nominal) {
    EXPECT_EQ(cached.answer.nominal->q, expected.nominal->q);
  }
  EXPECT_EQ(plan_server->service().deferred(), 1u);
  const auto counters = plan_server->on_demand()->counters();
  EXPECT_EQ(counters.solves_started, 1u);
  EXPECT_EQ(counters.cache_hits, 1u);

  const transport::PlanResult far = client.plan(testing::query(260.0 * kDeg, 0.0), 10s);
  ASSERT_EQ(far.call, CallStatus::kOk);
  EXPECT_EQ(far.answer.status, planner::PlanStatus::kOutsideStudy);
  EXPECT_NE(far.answer.message.find("heading 260.000 deg"), std::string::npos) << far.answer.message;
  EXPECT_NE(far.answer.message.find("bound of 30.000 deg"), std::string::npos) << far.answer.message;
  EXPECT_EQ(plan_server->on_demand()->counters().solves_started, 1u);
  EXPECT_EQ(client.stray_replies(), 0u);
}

TEST_F(OnDemandServiceTest, ServiceKeepsAnsweringWhileASolveRuns) {
  Gate gate;
  auto plan_server = server(server_participant, 30.0, &gate);
  transport::PlanClient waiting_client(client_participant);
  transport::Participant other_participant(test_options(), "other-client");
  transport::PlanClient other_client(other_participant);
  transport::PlanResult solved;
  std::thread asking([&] { solved = waiting_client.plan(testing::query(155.0 * kDeg, 0.0), 60s); });
  ASSERT_TRUE(gate.wait_entered()) << "the on-demand solve never started";
  // The solver thread is held mid-solve: requests for the study's direction are still answered.
  for (int r = 0; r < 20; ++r) {
    const transport::PlanResult result = other_client.plan(testing::query(180.0 * kDeg, 0.0), 10s);
    ASSERT_EQ(result.call, CallStatus::kOk) << "request " << r;
    EXPECT_FALSE(result.answer.solved_on_demand);
  }
  EXPECT_EQ(plan_server->on_demand()->counters().solves_finished, 0u);
  gate.release();
  asking.join();
  ASSERT_EQ(solved.call, CallStatus::kOk) << transport::to_string(solved.call);
  EXPECT_TRUE(solved.answer.solved_on_demand);
  EXPECT_NEAR(solved.answer.heading_rad, 155.0 * kDeg, 1e-12);
  EXPECT_EQ(plan_server->service().served(), 21u);
}

// A server destroyed while a request waits for its solve: the destructor cancels the solve and
// returns; the client sees a timeout, not a wrong reply.
TEST_F(OnDemandServiceTest, ShutdownDuringASolveReturns) {
  Gate gate;
  auto plan_server = server(server_participant, 30.0, &gate, /*max_pending=*/1);
  transport::PlanClient client(client_participant);
  transport::PlanResult result;
  std::thread asking([&] { result = client.plan(testing::query(155.0 * kDeg, 0.0), 5s); });
  ASSERT_TRUE(gate.wait_entered());
  // Releases the held solve once the destructor has stopped the planner: from then on a request
  // for another direction is answered INTERNAL_ERROR "stopping" (before, OUTSIDE_STUDY: busy).
  transport::Participant probe_participant(test_options(), "probe");
  transport::PlanClient probe(probe_participant);
  ASSERT_TRUE(probe.wait_for_service(10s));
  bool saw_stopping = false;
  std::thread opener([&] {
    for (int k = 0; k < 200 && !saw_stopping; ++k) {
      const transport::PlanResult r = probe.plan(testing::query(160.0 * kDeg, 0.0), 1s);
      saw_stopping = r.call == CallStatus::kOk && r.answer.status == planner::PlanStatus::kInternalError;
    }
    gate.release();
  });
  plan_server.reset();
  opener.join();
  asking.join();
  EXPECT_TRUE(saw_stopping);
  EXPECT_NE(result.call, CallStatus::kOk);
  EXPECT_EQ(client.stray_replies(), 0u);
}

}  // namespace
}  // namespace dockplan
