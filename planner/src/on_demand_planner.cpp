// On-demand solving: a queue of directions, one solver thread, an LRU cache of solved ones.

#include "dockplan/planner/on_demand_planner.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <list>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

namespace dockplan::planner {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;



// Thrown from the analysis's progress callback to end a solve at shutdown; not a
// std::exception, so nothing on the way mistakes it for a failure.
struct Cancelled {};

}  // namespace

struct OnDemandPlanner::State {
  // One solved direction: its one-direction analysis and a lookup over it.
  struct Solved {
    Analysis analysis;
    Eigen::Vector3d d;
    std::optional<PlanLookup> lookup;  // refers to analysis: a Solved never moves (held by pointer)

    PlanAnswer answer(const PlanQuery& query) const {
      PlanAnswer a = lookup->answer(query);
      a.solved_on_demand = true;
      return a;
    }
  };
  struct Waiter {
    PlanQuery query;
    Done done;
  };
  struct Pending {
    StudyDirection direction;
    Eigen::Vector3d d;
    std::vector<Waiter> waiters;
  };

  std::mutex mutex;
  std::condition_variable wake;
  std::atomic<bool> stopping{false};
  std::list<std::shared_ptr<const Solved>> cache;  // most recently used first
  std::list<Pending> pending;                      // the front one is being solved
  std::size_t waiting = 0;
  Counters counters;
  std::thread solver;
};

StudyDirection OnDemandPlanner::solved_direction(double heading_rad, double pitch_rad) {
  const auto round = [](double deg) { return std::round(deg * 1000.0) / 1000.0; };
  double heading = round(std::fmod(heading_rad / kDeg, 360.0));
  if (heading < 0.0) heading = round(heading + 360.0);
  if (heading >= 360.0) heading -= 360.0;
  double pitch = round(pitch_rad / kDeg);
  if (pitch == 0.0) pitch = 0.0;  // no -0 in names and tables
  if (heading == 0.0) heading = 0.0;
  return {heading, pitch};
}

OnDemandPlanner::OnDemandPlanner(const Analysis& analysis, const solver::KinematicChain& chain,
                                 const solver::ClearanceModel* clearance, const PlanLookupOptions& lookup,
                                 const OnDemandOptions& options)
    : analysis_(analysis),
      chain_(chain),
      clearance_(clearance),
      study_(analysis, chain, lookup),
      options_(options),
      state_(std::make_unique<State>()) {
  const auto bad = [](const char* field, double value, const char* rule) {
    throw std::invalid_argument(fmt::format("{} = {:.9g}: {}", field, value, rule));
  };
  if (!(options.bound_rad >= 0.0 && options.bound_rad <= std::numbers::pi)) {
    bad("on-demand bound_rad", options.bound_rad, "must be in [0, pi]");
  }
  if (options.cache_directions < 1) bad("on-demand cache_directions", options.cache_directions, "must be >= 1");
  if (options.max_pending_directions < 1) {
    bad("on-demand max_pending_directions", options.max_pending_directions, "must be >= 1");
  }
  if (options.max_waiting_queries < 1) bad("on-demand max_waiting_queries", options.max_waiting_queries, "must be >= 1");
  if (options.analysis.threads < 0) bad("on-demand analysis.threads", options.analysis.threads, "must be >= 0");
  if (options.bound_rad > 0.0 && analysis.study.collision_checking && clearance == nullptr) {
    throw std::invalid_argument(
        "on-demand solving: the study checks collisions, so a ClearanceModel of the arm is needed");
  }
  if (options.bound_rad > 0.0) state_->solver = std::thread([this] { run(); });
}

OnDemandPlanner::~OnDemandPlanner() { stop(); }

void OnDemandPlanner::stop() {
  {
    std::lock_guard lock(state_->mutex);
    state_->stopping = true;
  }
  state_->wake.notify_all();
  if (state_->solver.joinable()) state_->solver.join();
  std::lock_guard lock(state_->mutex);
  state_->pending.clear();
  state_->waiting = 0;
}

OnDemandPlanner::Counters OnDemandPlanner::counters() const {
  std::lock_guard lock(state_->mutex);
  return state_->counters;
}

std::optional<PlanAnswer> OnDemandPlanner::answer(const PlanQuery& query, Done done) {
  PlanAnswer answer = study_.answer(query);
  if (answer.status != PlanStatus::kOutsideStudy || analysis_.directions.empty()) return answer;
  const auto [nearest, study_angle] = study_.nearest(query.heading_rad, query.pitch_rad);
  const StudyDirection& near = analysis_.directions[static_cast<std::size_t>(nearest)].direction;
  const Eigen::Vector3d d = solver::travel_direction(query.heading_rad, query.pitch_rad);
  const double max_error = study_.options().max_direction_error_rad;
  const std::string asked = fmt::format("heading {:.3f} deg, pitch {:.3f} deg is {:.3f} deg from the nearest analysed "
                                   "direction (heading {:g} deg, pitch {:g} deg)",
                                   query.heading_rad / kDeg, query.pitch_rad / kDeg, study_angle / kDeg,
                                   near.heading_deg, near.pitch_deg);
  State& s = *state_;
  std::unique_lock lock(s.mutex);
  // A direction solved before.
  auto best = s.cache.end();
  double best_angle = max_error;
  for (auto it = s.cache.begin(); it != s.cache.end(); ++it) {
    const double angle = solver::angle_between((*it)->d, d);
    if (angle <= best_angle) best_angle = angle, best = it;
  }
  if (best != s.cache.end()) {
    s.cache.splice(s.cache.begin(), s.cache, best);
    const std::shared_ptr<const State::Solved> solved = s.cache.front();
    ++s.counters.cache_hits;
    lock.unlock();
    return solved->answer(query);
  }
  if (!(options_.bound_rad > 0.0)) {
    answer.message = asked + fmt::format(": farther than max_direction_error {:.3f} deg, and on-demand solving is off "
                                    "(bound 0 deg)", max_error / kDeg);
    return answer;
  }
  if (study_angle > options_.bound_rad) {
    answer.message = asked + fmt::format(": beyond the on-demand bound of {:.3f} deg", options_.bound_rad / kDeg);
    return answer;
  }
  if (s.stopping) {
    answer.status = PlanStatus::kInternalError;
    answer.message = "the planner is stopping: no on-demand solve";
    return answer;
  }
  const auto busy = [&](const char* why) {
    ++s.counters.busy;
    answer.status = PlanStatus::kBusy;
    answer.message = asked + fmt::format(": within the on-demand bound of {:.3f} deg, but {} ({} directions "
                                    "pending, {} queries waiting); ask again later",
                                    options_.bound_rad / kDeg, why, s.pending.size(), s.waiting);
    return answer;
  };
  if (s.waiting >= static_cast<std::size_t>(options_.max_waiting_queries)) {
    return busy("too many queries wait for solves");
  }
  for (State::Pending& pending : s.pending) {
    if (solver::angle_between(pending.d, d) <= max_error) {
      pending.waiters.push_back({query, std::move(done)});
      ++s.waiting;
      ++s.counters.joined;
      return std::nullopt;
    }
  }
  if (s.pending.size() >= static_cast<std::size_t>(options_.max_pending_directions)) {
    return busy("the solver has no room for another direction");
  }
  const StudyDirection direction = solved_direction(query.heading_rad, query.pitch_rad);
  State::Pending pending{direction, solver::travel_direction(direction.heading_deg * kDeg, direction.pitch_deg * kDeg), {}};
  pending.waiters.push_back({query, std::move(done)});
  s.pending.push_back(std::move(pending));
  ++s.waiting;
  lock.unlock();
  s.wake.notify_all();
  return std::nullopt;
}

void OnDemandPlanner::run() {
  State& s = *state_;
  const auto log = [&](const std::string& line) {
    if (options_.log) options_.log(line);
  };
  std::unique_lock lock(s.mutex);
  for (;;) {
    s.wake.wait(lock, [&] { return s.stopping || !s.pending.empty(); });
    if (s.stopping) return;
    const StudyDirection direction = s.pending.front().direction;
    const Eigen::Vector3d direction_d = s.pending.front().d;
    ++s.counters.solves_started;
    lock.unlock();

    const std::string name = fmt::format("heading {:g} deg, pitch {:g} deg", direction.heading_deg, direction.pitch_deg);
    log("on-demand solve of " + name + ": started");
    const auto started = std::chrono::steady_clock::now();
    std::shared_ptr<State::Solved> solved;
    std::string error;
    try {
      Study study = analysis_.study;
      study.directions = {direction};
      AnalysisOptions analysis_options = options_.analysis;
      analysis_options.search = analysis_.search;  // search as the study's directions were
      analysis_options.progress = [&s](std::string_view) {
        if (s.stopping) throw Cancelled{};
      };
      solved = std::make_shared<State::Solved>();
      solved->analysis = analyze(chain_, clearance_, study, analysis_options);
      solved->analysis.model_name = analysis_.model_name;
      solved->analysis.model_sha256 = analysis_.model_sha256;
      solved->analysis.limits_sha256 = analysis_.limits_sha256;
      solved->d = direction_d;
      solved->lookup.emplace(solved->analysis, chain_, study_.options());
    } catch (const Cancelled&) {
      return;  // stop() drops the waiters
    } catch (const std::exception& e) {
      solved.reset();
      error = e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    lock.lock();
    if (s.stopping) return;
    std::vector<State::Waiter> waiters = std::move(s.pending.front().waiters);
    s.pending.pop_front();
    s.waiting -= waiters.size();
    if (solved) {
      s.cache.push_front(solved);
      if (s.cache.size() > static_cast<std::size_t>(options_.cache_directions)) {
        s.cache.pop_back();
        ++s.counters.evicted;
      }
      ++s.counters.solves_finished;
    } else {
      ++s.counters.solves_failed;
    }
    lock.unlock();

    if (solved) {
      const DirectionAnalysis& d = solved->analysis.directions.front();
      log(fmt::format("on-demand solve of {}: done in {:.3f} s, {} feasible and {} guaranteed paths; {} queries answered",
                 name.c_str(), seconds, d.feasible.count, d.guaranteed.count, waiters.size()));
    } else {
      log("on-demand solve of " + name + ": failed: " + error);
    }
    for (State::Waiter& waiter : waiters) {
      PlanAnswer answer;
      if (solved) {
        answer = solved->answer(waiter.query);
      } else {
        answer = study_.answer(waiter.query);  // provenance
        answer.status = PlanStatus::kInternalError;
        answer.message = "on-demand solve of " + name + " failed: " + error;
      }
      try {
        waiter.done(std::move(answer));
      } catch (const std::exception& e) {
        log(std::string("on-demand: a waiting query's callback threw: ") + e.what());
      }
    }
    lock.lock();
  }
}

}  // namespace dockplan::planner
