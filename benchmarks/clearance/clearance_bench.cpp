// ClearanceModel queries on the reference arm at random configurations within the joint limits.
// "all": every configuration (about 44% collide with the DS body, so is_clear often exits early);
// "clear": only configurations at least 0.02 m clear, where is_clear must settle every pair.
// The *_Latency benchmarks time each call and report its median and p99 in ns.

#include <algorithm>
#include <chrono>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "dockplan/solver/collision/clearance.hpp"

namespace {

using dockplan::solver::ClearanceModel;
using dockplan::solver::ClearancePair;
using dockplan::solver::JointVector;
using dockplan::solver::KinematicChain;
using dockplan::solver::PairDistance;

const std::string& urdf() {
  static const std::string path = std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf";
  return path;
}
const KinematicChain& chain() {
  static const KinematicChain c = KinematicChain::FromUrdfFile(urdf());
  return c;
}
const ClearanceModel& model() {
  static const ClearanceModel m = ClearanceModel::Load(chain(), urdf());
  return m;
}

std::vector<JointVector> random_configurations(bool clear_only) {
  std::mt19937_64 rng(42);
  std::vector<JointVector> out;
  while (out.size() < 4096) {
    JointVector q(chain().dof());
    for (int i = 0; i < chain().dof(); ++i) {
      q[i] = std::uniform_real_distribution<double>(chain().joint(i).limits.lower,
                                                    chain().joint(i).limits.upper)(rng);
    }
    if (!clear_only || model().min_clearance(q.data()) >= 0.02) out.push_back(q);
  }
  return out;
}
const std::vector<JointVector>& configurations(bool clear_only) {
  static const std::vector<JointVector> all = random_configurations(false);
  static const std::vector<JointVector> clear = random_configurations(true);
  return clear_only ? clear : all;
}

void BM_IsClear(benchmark::State& state) {
  const auto& qs = configurations(state.range(0) != 0);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model().is_clear(qs[k++ % qs.size()].data(), 0.02));
  }
}
BENCHMARK(BM_IsClear)->ArgName("clear_only")->Arg(0)->Arg(1);

void BM_MinClearance(benchmark::State& state) {
  const auto& qs = configurations(state.range(0) != 0);
  std::size_t k = 0;
  ClearancePair which;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model().min_clearance(qs[k++ % qs.size()].data(), &which));
  }
}
BENCHMARK(BM_MinClearance)->ArgName("clear_only")->Arg(0)->Arg(1);

// Arg: exact_below in mm (0: every pair exact; 70: clearance 0.02 m + 0.05 m margin).
void BM_PairDistances(benchmark::State& state) {
  const auto& qs = configurations(true);
  const double exact_below =
      state.range(0) == 0 ? std::numeric_limits<double>::infinity() : 1e-3 * double(state.range(0));
  std::size_t k = 0;
  std::vector<PairDistance> out;
  for (auto _ : state) {
    model().pair_distances(qs[k++ % qs.size()].data(), &out, exact_below);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_PairDistances)->ArgName("exact_below_mm")->Arg(0)->Arg(70);

void BM_DistanceGradient(benchmark::State& state) {
  const auto& qs = configurations(true);
  std::vector<std::vector<PairDistance>> distances(qs.size());
  for (std::size_t k = 0; k < qs.size(); ++k) model().pair_distances(qs[k].data(), &distances[k]);
  double grad[dockplan::solver::kMaxDof];
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % qs.size();
    model().distance_gradient(qs[i].data(), distances[i].front(), grad);
    benchmark::DoNotOptimize(grad);
  }
}
BENCHMARK(BM_DistanceGradient);

// Per-call wall time of one query over the configurations: median and p99 as counters.
template <typename Call>
void latency(benchmark::State& state, const std::vector<JointVector>& qs, Call call) {
  std::vector<double> ns;
  ns.reserve(qs.size());
  for (auto _ : state) {
    ns.clear();
    for (const JointVector& q : qs) {
      const auto t0 = std::chrono::steady_clock::now();
      call(q.data());
      const auto t1 = std::chrono::steady_clock::now();
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
  }
  std::sort(ns.begin(), ns.end());
  state.counters["median_ns"] = ns[ns.size() / 2];
  state.counters["p99_ns"] = ns[ns.size() * 99 / 100];
  state.counters["max_ns"] = ns.back();
}

void BM_IsClear_Latency(benchmark::State& state) {
  latency(state, configurations(state.range(0) != 0),
          [](const double* q) { benchmark::DoNotOptimize(model().is_clear(q, 0.02)); });
}
BENCHMARK(BM_IsClear_Latency)->ArgName("clear_only")->Arg(0)->Arg(1);

void BM_MinClearance_Latency(benchmark::State& state) {
  latency(state, configurations(state.range(0) != 0),
          [](const double* q) { benchmark::DoNotOptimize(model().min_clearance(q)); });
}
BENCHMARK(BM_MinClearance_Latency)->ArgName("clear_only")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
