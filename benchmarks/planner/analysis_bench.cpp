// Costs of the pieces of a dockability analysis on the reference arm: one multi-start solve, one
// continuation step, the metric of a direction, a whole quick study.

#include <chrono>
#include <numbers>

#include <benchmark/benchmark.h>

#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/dockability_metric.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"

namespace dockplan::planner {
namespace {

const char* const kUrdf = DOCKPLAN_SOURCE_DIR "/models/reference_5dof.urdf";

const solver::KinematicChain& chain() {
  static const auto c = solver::KinematicChain::FromUrdfFile(kUrdf);
  return c;
}
const solver::ClearanceModel& clearance() {
  static const auto c = solver::ClearanceModel::Load(chain(), kUrdf);
  return c;
}

solver::ApproachPath path(double u, double v) {
  return solver::ApproachPath(solver::ApproachDirection::FromDegrees(180.0, 0.0), u, v,
                              chain().X_R_fixed("base_link").translation());
}

// One path's multi-start solve. Ipopt runs only where the LM solutions leave a continuum to move
// along (axis mode on this 5-joint arm) or the clearance rejected them: in full mode ipopt:8
// runs none at this path (with or without clearance), so every case reports the Ipopt runs it
// measured, and a case named for Ipopt that runs none is an error (failing the smoke test).
void BM_SolveAll(benchmark::State& state) {
  solver::DockingPoseOptions options;
  options.constrained_attempts = static_cast<int>(state.range(0));
  if (state.range(2)) options.mode = solver::OrientationMode::kAxis;
  const solver::DockingPoseSolver solver(chain(), state.range(1) ? &clearance() : nullptr, options);
  const auto p = path(0.1, 0.2);
  std::size_t poses = 0;
  int ipopt_runs = 0;
  for (auto _ : state) {
    auto result = solver.solve_all(p);
    poses = result.poses.size();
    ipopt_runs = result.constrained_solves;
    benchmark::DoNotOptimize(result);
  }
  if (options.constrained_attempts > 0 && ipopt_runs == 0) {
    state.SkipWithError("this case runs no Ipopt solve: it would measure the LM path only");
  }
  state.counters["poses"] = static_cast<double>(poses);
  state.counters["ipopt_runs"] = ipopt_runs;
}
BENCHMARK(BM_SolveAll)
    ->ArgNames({"ipopt", "clearance", "axis"})
    ->Args({0, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 0, 1})
    ->Args({8, 0, 1})
    ->Args({8, 1, 1})
    ->Unit(benchmark::kMicrosecond);

// solve_all over a coarse grid (every 0.2 m over ±1.2 m), heading 180°, pitch 0°: the multi-start
// seeding of the analysis. Reports the slowest path and the Ipopt runs over the grid (the
// analysis gives full mode on this arm no Ipopt attempts: its poses are isolated points).
void BM_SolveAllGrid(benchmark::State& state) {
  solver::DockingPoseOptions options;
  options.constrained_attempts = static_cast<int>(state.range(0));
  if (state.range(1)) options.mode = solver::OrientationMode::kAxis;
  const solver::DockingPoseSolver solver(chain(), nullptr, options);
  double slowest_ms = 0.0, su = 0.0, sv = 0.0;
  int ipopt_runs = 0;
  for (auto _ : state) {
    ipopt_runs = 0;
    for (int i = -6; i <= 6; ++i) {
      for (int j = -6; j <= 6; ++j) {
        const auto t0 = std::chrono::steady_clock::now();
        const solver::PathPoses result = solver.solve_all(path(0.2 * i, 0.2 * j));
        benchmark::DoNotOptimize(result);
        ipopt_runs += result.constrained_solves;
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (ms > slowest_ms) slowest_ms = ms, su = 0.2 * i, sv = 0.2 * j;
      }
    }
  }
  if (options.constrained_attempts > 0 && ipopt_runs == 0) {
    state.SkipWithError("this case runs no Ipopt solve: it would measure the LM path only");
  }
  state.counters["slowest_ms"] = slowest_ms;
  state.counters["slowest_u"] = su;
  state.counters["slowest_v"] = sv;
  state.counters["ipopt_runs"] = ipopt_runs;
}
BENCHMARK(BM_SolveAllGrid)
    ->ArgNames({"ipopt", "axis"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({8, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_SolveAllInfeasible(benchmark::State& state) {
  const solver::DockingPoseSolver solver(chain(), nullptr, {});
  const auto p = path(0.0, 1.05);  // within the reach sphere, above the arm: no pose
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve_all(p));
}
BENCHMARK(BM_SolveAllInfeasible)->Unit(benchmark::kMicrosecond);

// One continuation step: every pose of a path seeded from its neighbour's poses, 2.5 cm away.
void BM_SolveFromNeighbour(benchmark::State& state) {
  const solver::DockingPoseSolver solver(chain(), state.range(0) ? &clearance() : nullptr, {});
  std::vector<solver::JointVector> seeds;
  for (const auto& pose : solver.solve_all(path(0.1, 0.2)).poses) seeds.push_back(pose.q);
  const auto p = path(0.125, 0.2);
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve_from(p, seeds));
  state.counters["seeds"] = static_cast<double>(seeds.size());
}
BENCHMARK(BM_SolveFromNeighbour)->Arg(0)->Arg(1)->ArgName("clearance")->Unit(benchmark::kMicrosecond);

void BM_AnalyzeQuick(benchmark::State& state) {
  const Study study = load_study(DOCKPLAN_SOURCE_DIR "/models/studies/quick.yaml");
  AnalysisOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(analyze(chain(), &clearance(), study, options));
}
BENCHMARK(BM_AnalyzeQuick)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

// The reference study (35 directions, 385,875 paths, collision checking) at several multi-start
// spacings: wall time and what was found (the figures the targets are about).
void BM_AnalyzeReference(benchmark::State& state) {
  const Study study = load_study(DOCKPLAN_SOURCE_DIR "/models/studies/reference.yaml");
  AnalysisOptions options;
  options.search.seed_spacing_m = static_cast<double>(state.range(0)) / 1000.0;
  options.search.multistart_seeds = static_cast<int>(state.range(1));
  double poses = 0.0, feasible = 0.0, guaranteed = 0.0;
  for (auto _ : state) {
    const Analysis a = analyze(chain(), &clearance(), study, options);
    poses = feasible = guaranteed = 0.0;
    for (const auto& d : a.directions) {
      poses += static_cast<double>(d.poses.size());
      feasible += d.feasible.count;
      guaranteed += d.guaranteed.count;
    }
  }
  state.counters["poses"] = poses;
  state.counters["feasible"] = feasible;
  state.counters["guaranteed"] = guaranteed;
}
// The defaults only (each run is seconds); pass other spacings and seed counts by editing Args.
BENCHMARK(BM_AnalyzeReference)->Args({200, 16})->ArgNames({"spacing_mm", "seeds"})->Unit(benchmark::kSecond)
    ->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace dockplan::planner

BENCHMARK_MAIN();
