#pragma once
// Plans for directions the study did not analyse (docs/design.md "Data flow" 2, "or on-demand
// solve"): a query near a study direction is looked up; one farther out, but within a bound, is
// solved by analysing that single direction with the study's grid, thresholds and policy (the
// same dockability analysis, so its answer equals what the study would have given had it held
// the direction) on a solver thread of its own, and kept in a bounded in-memory cache.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {

/// Settings of OnDemandPlanner; defaults in brackets.
struct OnDemandOptions {
  /// Farthest a query may be from the nearest study direction and still be solved on demand,
  /// rad, in [0, π] [20° = 0.349]; 0 turns on-demand solving off. Queries within
  /// PlanLookupOptions::max_direction_error_rad of a study (or solved) direction are looked up.
  double bound_rad = 0.3490658504;
  /// Solved directions kept in memory; the least recently used is dropped when a new one
  /// arrives and the cache is full [16], >= 1. Each holds one direction's analysis (for the
  /// reference study's 105 x 105 grid, a few MB).
  int cache_directions = 16;
  /// Directions queued or being solved at once [4], >= 1. A query that would need another one
  /// is answered kBusy.
  int max_pending_directions = 4;
  /// Queries waiting for a solve at once [64], >= 1; more are answered kBusy.
  int max_waiting_queries = 64;
  /// How a direction is analysed [AnalysisOptions defaults, but threads 1: a solve leaves the
  /// other cores to serving]. `search` is ignored: the analysis's own (Analysis::search, read
  /// from analysis.json) is used, so on-demand answers search as the analysed ones did.
  /// progress is the planner's own (it cancels a solve at shutdown).
  AnalysisOptions analysis = [] {
    AnalysisOptions options;
    options.threads = 1;
    return options;
  }();
  /// Called with a line when a solve starts and when it ends (with its time), from the solver
  /// thread; may be empty.
  std::function<void(std::string_view)> log;
};

/// Answers plan queries from an analysis and from single directions solved on demand. The
/// analysis, chain and clearance model must outlive it. answer() is thread-safe and never
/// blocks on a solve.
class OnDemandPlanner {
 public:
  /// Receives the answer of a query that waited for a solve.
  using Done = std::function<void(PlanAnswer answer)>;

  /// clearance: needed (non-null) when the study checks collisions and on-demand solving is on.
  /// Throws std::invalid_argument naming the option for an out-of-range one, or when the
  /// clearance model is missing; and as PlanLookup's constructor does.
  OnDemandPlanner(const Analysis& analysis, const solver::KinematicChain& chain,
                  const solver::ClearanceModel* clearance, const PlanLookupOptions& lookup = {},
                  const OnDemandOptions& options = {});
  /// stop(), then frees the cache.
  ~OnDemandPlanner();
  OnDemandPlanner(const OnDemandPlanner&) = delete;
  OnDemandPlanner& operator=(const OnDemandPlanner&) = delete;

  /// The answer at once: looked up in the study or in a solved direction (solved_on_demand
  /// true), or kBadRequest, or kOutsideStudy (beyond the bound), or kBusy (within the bound but
  /// no room for another solve); the message names the queried angles and the bound. Or, when the query's direction must be
  /// solved first (or is being solved for an earlier query), nullopt: done is then called once
  /// with the answer, from the solver thread, when the solve ends (kInternalError if it failed),
  /// unless stop() comes first.
  std::optional<PlanAnswer> answer(const PlanQuery& query, Done done);

  /// Cancels the solve in progress (the analysis stops at its next progress report, a tenth of
  /// its multi-start paths; or it runs to its end), drops the waiting queries without calling
  /// their done, and joins the solver thread. Afterwards answer() still answers lookups and
  /// answers kInternalError ("stopping") instead of solving. Idempotent.
  void stop();

  const PlanLookup& study_lookup() const { return study_; }
  const OnDemandOptions& options() const { return options_; }

  /// What the planner has done so far.
  struct Counters {
    std::uint64_t solves_started = 0;
    std::uint64_t solves_finished = 0;  ///< with a result (cached)
    std::uint64_t solves_failed = 0;    ///< the analysis threw (the waiters got kInternalError)
    std::uint64_t cache_hits = 0;       ///< queries answered from a solved direction at once
    std::uint64_t joined = 0;           ///< queries that waited for a solve another query began
    std::uint64_t busy = 0;             ///< queries refused for lack of solver room
    std::uint64_t evicted = 0;          ///< solved directions dropped from the full cache
  };
  Counters counters() const;

  /// The direction a query is solved for: heading in [0°, 360°) and pitch, both rounded to
  /// 0.001° (so 240° asked in radians is solved as 240, not 239.99999999999997).
  static StudyDirection solved_direction(double heading_rad, double pitch_rad);

 private:
  struct State;
  void run();

  const Analysis& analysis_;
  const solver::KinematicChain& chain_;
  const solver::ClearanceModel* clearance_;
  PlanLookup study_;
  OnDemandOptions options_;
  std::unique_ptr<State> state_;
};

}  // namespace dockplan::planner
