// OnDemandPlanner on the reference arm with a small real study (one direction, 9 x 9 paths):
// a direction outside the study is solved and answers as an analysis of that direction does,
// then is looked up; beyond the bound the answer is OUTSIDE_STUDY; a busy solver refuses, a
// query for a direction being solved waits for that solve; stop() cancels.

#include "dockplan/planner/on_demand_planner.hpp"

#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "dockplan/planner/dockability_analysis.hpp"

namespace dockplan::planner {
namespace {

using namespace std::chrono_literals;
constexpr double kDeg = std::numbers::pi / 180.0;

const solver::KinematicChain& chain() {
  static const auto c = solver::KinematicChain::FromUrdfFile(DOCKPLAN_SOURCE_DIR "/models/reference_5dof.urdf");
  return c;
}

Study small_study(const std::string& headings) {
  return parse_study("name: small\ndirections: {heading_deg: " + headings + R"(, pitch_deg: [0]}
grid: {extent_m: 0.4, step_m: 0.1}
d_th_m: 0.15
v_th_mps: 0.15
)",
                     "small.yaml");
}

const Analysis& study_analysis() {
  static const Analysis a = [] {
    Analysis analysis = analyze(chain(), nullptr, small_study("[180]"));
    analysis.model_sha256 = std::string(64, 'd');
    return analysis;
  }();
  return a;
}

PlanQuery query(double heading_deg, double pitch_deg = 0.0) {
  PlanQuery q;
  q.heading_rad = heading_deg * kDeg;
  q.pitch_rad = pitch_deg * kDeg;
  q.offset_m = Eigen::Vector2d(0.1, -0.1);
  return q;
}

// The answer of a query that may wait for a solve (bounded wait; a test never hangs).
PlanAnswer answer_of(OnDemandPlanner& planner, const PlanQuery& q, bool* waited = nullptr) {
  auto promise = std::make_shared<std::promise<PlanAnswer>>();
  auto future = promise->get_future();
  std::optional<PlanAnswer> now = planner.answer(q, [promise](PlanAnswer a) { promise->set_value(std::move(a)); });
  if (waited) *waited = !now;
  if (now) return *now;
  if (future.wait_for(120s) != std::future_status::ready) ADD_FAILURE() << "no answer within 120 s";
  return future.get();
}

void expect_same_plan(const PlanAnswer& got, const PlanAnswer& expected) {
  ASSERT_EQ(got.status, expected.status) << got.message;
  EXPECT_EQ(got.heading_rad, expected.heading_rad);
  EXPECT_EQ(got.pitch_rad, expected.pitch_rad);
  EXPECT_EQ(got.direction_error_rad, expected.direction_error_rad);
  ASSERT_EQ(got.inscribed.has_value(), expected.inscribed.has_value());
  if (got.inscribed) {
    EXPECT_EQ(got.inscribed->u_m, expected.inscribed->u_m);
    EXPECT_EQ(got.inscribed->v_m, expected.inscribed->v_m);
    EXPECT_EQ(got.inscribed->guaranteed_offset_m, expected.inscribed->guaranteed_offset_m);
  }
  ASSERT_EQ(got.mec.has_value(), expected.mec.has_value());
  if (got.mec) {
    EXPECT_EQ(got.mec->radius_m, expected.mec->radius_m);
  }
  ASSERT_EQ(got.nominal.has_value(), expected.nominal.has_value());
  if (got.nominal) {
    EXPECT_EQ(got.nominal->q, expected.nominal->q);
    EXPECT_EQ(got.nominal->s_m, expected.nominal->s_m);
  }
  ASSERT_TRUE(got.at_offset && expected.at_offset);
  EXPECT_EQ(got.at_offset->metric_mps, expected.at_offset->metric_mps);
  EXPECT_EQ(got.at_offset->in_guaranteed_region, expected.at_offset->in_guaranteed_region);
  EXPECT_EQ(got.model_sha256, expected.model_sha256);
}

OnDemandOptions options(double bound_deg) {
  OnDemandOptions o;
  o.bound_rad = bound_deg * kDeg;
  return o;
}

TEST(OnDemandPlanner, SolvesADirectionOutsideTheStudyAsItsAnalysisWouldThenLooksItUp) {
  OnDemandPlanner planner(study_analysis(), chain(), nullptr, {}, options(30.0));
  bool waited = false;
  const PlanAnswer solved = answer_of(planner, query(200.0), &waited);
  EXPECT_TRUE(waited) << "a direction 20 deg from the study must be solved first";
  ASSERT_NE(solved.status, PlanStatus::kOutsideStudy) << solved.message;
  EXPECT_TRUE(solved.solved_on_demand);
  EXPECT_EQ(solved.heading_rad, 200.0 * kDeg);

  // What an analysis of exactly that direction, with the study's settings, answers.
  Analysis expected_analysis = analyze(chain(), nullptr, small_study("[200]"));
  expected_analysis.model_sha256 = study_analysis().model_sha256;
  const PlanLookup expected_lookup(expected_analysis, chain());
  expect_same_plan(solved, expected_lookup.answer(query(200.0)));
  ASSERT_EQ(expected_analysis.directions[0].feasible.count > 0, true) << "the test direction should be dockable";

  // 201 deg is within max_direction_error (5 deg) of the solved 200: a lookup, no new solve.
  const PlanAnswer again = answer_of(planner, query(201.0), &waited);
  EXPECT_FALSE(waited);
  EXPECT_TRUE(again.solved_on_demand);
  expect_same_plan(again, expected_lookup.answer(query(201.0)));
  const auto counters = planner.counters();
  EXPECT_EQ(counters.solves_started, 1u);
  EXPECT_EQ(counters.solves_finished, 1u);
  EXPECT_EQ(counters.cache_hits, 1u);

  // The study's own direction is looked up, not solved.
  const PlanAnswer analysed = answer_of(planner, query(181.0), &waited);
  EXPECT_FALSE(waited);
  EXPECT_FALSE(analysed.solved_on_demand);
  EXPECT_EQ(analysed.heading_rad, 180.0 * kDeg);
}

// The study was analysed with another pose search than the default (as analysis.json records
// it): the on-demand solve searches the same way, not with the default.
TEST(OnDemandPlanner, SolvesWithTheAnalysisPoseSearch) {
  const PoseSearch sparse{.seed_spacing_m = 0.4, .multistart_seeds = 2, .max_sweeps = 0};
  AnalysisOptions sparse_options;
  sparse_options.search = sparse;
  Analysis study = analyze(chain(), nullptr, small_study("[180]"), sparse_options);
  study.model_sha256 = std::string(64, 'd');
  ASSERT_EQ(study.search, sparse);
  Analysis expected = analyze(chain(), nullptr, small_study("[200]"), sparse_options);
  expected.model_sha256 = study.model_sha256;
  const Analysis with_defaults = analyze(chain(), nullptr, small_study("[200]"));
  ASSERT_NE(expected.directions[0].metric_mps, with_defaults.directions[0].metric_mps)
      << "the test needs a search whose result differs from the default's";

  OnDemandPlanner planner(study, chain(), nullptr, {}, options(30.0));
  const PlanAnswer solved = answer_of(planner, query(200.0));
  ASSERT_TRUE(solved.solved_on_demand) << solved.message;
  expect_same_plan(solved, PlanLookup(expected, chain()).answer(query(200.0)));
}

TEST(OnDemandPlanner, BeyondTheBoundOrOffIsOutsideStudyNamingAnglesAndBound) {
  OnDemandPlanner planner(study_analysis(), chain(), nullptr, {}, options(30.0));
  bool waited = true;
  const PlanAnswer far = answer_of(planner, query(240.0, 10.0), &waited);
  EXPECT_FALSE(waited);
  EXPECT_EQ(far.status, PlanStatus::kOutsideStudy);
  EXPECT_NE(far.message.find("heading 240.000 deg, pitch 10.000 deg"), std::string::npos) << far.message;
  EXPECT_NE(far.message.find("beyond the on-demand bound of 30.000 deg"), std::string::npos) << far.message;
  EXPECT_EQ(planner.counters().solves_started, 0u);

  OnDemandPlanner off(study_analysis(), chain(), nullptr, {}, options(0.0));
  const PlanAnswer refused = answer_of(off, query(200.0), &waited);
  EXPECT_FALSE(waited);
  EXPECT_EQ(refused.status, PlanStatus::kOutsideStudy);
  EXPECT_NE(refused.message.find("on-demand solving is off"), std::string::npos) << refused.message;
}

TEST(OnDemandPlanner, LeastRecentlyUsedDirectionIsDroppedFromAFullCache) {
  OnDemandOptions o = options(30.0);
  o.cache_directions = 1;
  OnDemandPlanner planner(study_analysis(), chain(), nullptr, {}, o);
  EXPECT_TRUE(answer_of(planner, query(200.0)).solved_on_demand);
  EXPECT_TRUE(answer_of(planner, query(160.0)).solved_on_demand);
  bool waited = false;
  EXPECT_TRUE(answer_of(planner, query(200.0), &waited).solved_on_demand);
  EXPECT_TRUE(waited) << "200 deg should have been dropped for 160 deg";
  const auto counters = planner.counters();
  EXPECT_EQ(counters.solves_started, 3u);
  EXPECT_EQ(counters.evicted, 2u);
}

// Holds the solver thread at the start of its next solve (its "started" log line) until released.
class SolverGate {
 public:
  void log(std::string_view line) {
    if (line.find(": started") == std::string_view::npos) return;
    std::unique_lock lock(mutex_);
    entered_ = true;
    changed_.notify_all();
    changed_.wait(lock, [&] { return open_; });
  }
  bool wait_entered() {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, 60s, [&] { return entered_; });
  }
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    changed_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool entered_ = false, open_ = false;
};

TEST(OnDemandPlanner, QueriesForADirectionBeingSolvedWaitForItAndAFullSolverRefuses) {
  SolverGate gate;
  OnDemandOptions o = options(30.0);
  o.max_pending_directions = 1;
  o.log = [&gate](std::string_view line) { gate.log(line); };
  OnDemandPlanner planner(study_analysis(), chain(), nullptr, {}, o);
  auto first = std::make_shared<std::promise<PlanAnswer>>();
  auto second = std::make_shared<std::promise<PlanAnswer>>();
  EXPECT_FALSE(planner.answer(query(200.0), [first](PlanAnswer a) { first->set_value(std::move(a)); }));
  ASSERT_TRUE(gate.wait_entered());
  // The same direction (within 5 deg) joins the solve; another direction finds no room.
  EXPECT_FALSE(planner.answer(query(202.0), [second](PlanAnswer a) { second->set_value(std::move(a)); }));
  const std::optional<PlanAnswer> busy = planner.answer(query(160.0), [](PlanAnswer) { ADD_FAILURE(); });
  ASSERT_TRUE(busy);
  EXPECT_EQ(busy->status, PlanStatus::kBusy);
  EXPECT_NE(busy->message.find("no room for another direction"), std::string::npos) << busy->message;
  // Lookups go on while the solver works.
  const std::optional<PlanAnswer> analysed = planner.answer(query(180.0), [](PlanAnswer) { ADD_FAILURE(); });
  ASSERT_TRUE(analysed);
  EXPECT_NE(analysed->status, PlanStatus::kOutsideStudy);
  gate.open();
  auto first_answer = first->get_future();
  auto second_answer = second->get_future();
  ASSERT_EQ(first_answer.wait_for(120s), std::future_status::ready);
  ASSERT_EQ(second_answer.wait_for(120s), std::future_status::ready);
  const PlanAnswer a = first_answer.get(), b = second_answer.get();
  EXPECT_TRUE(a.solved_on_demand && b.solved_on_demand);
  EXPECT_EQ(a.heading_rad, b.heading_rad);
  EXPECT_NEAR(b.direction_error_rad, 2.0 * kDeg, 1e-9);
  const auto counters = planner.counters();
  EXPECT_EQ(counters.solves_started, 1u);
  EXPECT_EQ(counters.joined, 1u);
  EXPECT_EQ(counters.busy, 1u);
}

TEST(OnDemandPlanner, StopCancelsTheSolveAndDropsItsQueries) {
  SolverGate gate;
  OnDemandOptions o = options(30.0);
  o.max_pending_directions = 1;  // 160 deg below is refused (busy) until stop() begins
  o.log = [&gate](std::string_view line) { gate.log(line); };
  OnDemandPlanner planner(study_analysis(), chain(), nullptr, {}, o);
  bool called = false;
  EXPECT_FALSE(planner.answer(query(200.0), [&called](PlanAnswer) { called = true; }));
  ASSERT_TRUE(gate.wait_entered());
  std::thread stopper([&] { planner.stop(); });
  // Once stop() has begun, a query that needs a solve is refused as "stopping"; only then let
  // the held solve start.
  bool stopping = false;
  for (int k = 0; k < 6000 && !stopping; ++k) {
    const auto now = planner.answer(query(160.0), [](PlanAnswer) { ADD_FAILURE(); });
    stopping = now && now->status == PlanStatus::kInternalError;
    if (!stopping) std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(stopping);
  gate.open();
  stopper.join();
  EXPECT_FALSE(called);
  EXPECT_EQ(planner.counters().solves_finished, 0u);
  const std::optional<PlanAnswer> after = planner.answer(query(160.0), [](PlanAnswer) { ADD_FAILURE(); });
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, PlanStatus::kInternalError);
  EXPECT_NE(after->message.find("stopping"), std::string::npos);
}

TEST(OnDemandPlanner, BadOptionsNameTheField) {
  OnDemandOptions o = options(200.0);
  EXPECT_THROW(OnDemandPlanner(study_analysis(), chain(), nullptr, {}, o), std::invalid_argument);
  o = options(20.0);
  o.cache_directions = 0;
  try {
    OnDemandPlanner planner(study_analysis(), chain(), nullptr, {}, o);
    ADD_FAILURE() << "cache_directions 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cache_directions = 0"), std::string::npos) << e.what();
  }
  EXPECT_EQ(OnDemandPlanner::solved_direction(-150.0 * kDeg, 15.0 * kDeg).heading_deg, 210.0);
  EXPECT_EQ(OnDemandPlanner::solved_direction(240.0 * kDeg, 0.0).heading_deg, 240.0);
  EXPECT_EQ(OnDemandPlanner::solved_direction(240.0 * kDeg, -15.0 * kDeg).pitch_deg, -15.0);
}

}  // namespace
}  // namespace dockplan::planner
