// Google Benchmark of the joint-motion planners on the reference arm: the analytic synchronized
// profile (the fast path) and the Ipopt transcription, over a fixed set of random requests.

#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "dockplan/solver/motion/time_optimal_motion.hpp"

namespace {

using namespace dockplan::solver;

const MotionLimits& limits() {
  static const MotionLimits L = MotionLimits::FromChain(KinematicChain::FromUrdfFile(
      std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf"));
  return L;
}

std::vector<MotionInput> requests(bool moving) {
  const MotionLimits& L = limits();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<MotionInput> out;
  for (int c = 0; c < 64; ++c) {
    MotionInput in{JointVector(L.dof()), JointVector::Zero(L.dof()), JointVector(L.dof()), {}};
    for (int i = 0; i < L.dof(); ++i) {
      const double mid = 0.5 * (L.lower()[i] + L.upper()[i]), half = 0.4 * (L.upper()[i] - L.lower()[i]);
      in.q0[i] = mid + unit(rng) * half;
      in.qf[i] = mid + unit(rng) * half;
      if (moving) in.v0[i] = 0.5 * unit(rng) * L.velocity()[i];
    }
    out.push_back(in);
  }
  return out;
}

void BM_SynchronizedProfileRestToRest(benchmark::State& state) {
  const std::vector<MotionInput> in = requests(false);
  SynchronizedProfile profile;
  std::size_t c = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synchronized_profile(limits(), in[c++ % in.size()], &profile));
    benchmark::DoNotOptimize(profile.duration());
  }
}
BENCHMARK(BM_SynchronizedProfileRestToRest);

void BM_SynchronizedProfileMovingStart(benchmark::State& state) {
  const std::vector<MotionInput> in = requests(true);
  SynchronizedProfile profile;
  std::size_t c = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synchronized_profile(limits(), in[c++ % in.size()], &profile));
    benchmark::DoNotOptimize(profile.duration());
  }
}
BENCHMARK(BM_SynchronizedProfileMovingStart);

// Args: segments, formulation (0 condensed, 1 full state), jerk limit / acceleration limit (1/s,
// 0: none).
void BM_IpoptTimeOptimal(benchmark::State& state) {
  const std::vector<MotionInput> in = requests(false);
  TimeOptimalOptions options;
  options.segments = static_cast<int>(state.range(0));
  options.formulation = state.range(1) == 0 ? Formulation::kCondensed : Formulation::kFullState;
  MotionLimits L = limits();
  if (state.range(2) > 0) L = L.WithJerk(static_cast<double>(state.range(2)) * L.acceleration());
  TimeOptimalMotion motion(L, options);
  MotionOutput out;
  std::size_t c = 0;
  for (auto _ : state) benchmark::DoNotOptimize(motion.solve(in[c++ % in.size()], &out));
  state.SetLabel(std::string(state.range(1) == 0 ? "condensed" : "full-state") +
                 (state.range(2) > 0 ? ", jerk-limited" : ""));
}
BENCHMARK(BM_IpoptTimeOptimal)
    ->Args({11, 0, 0})
    ->Args({16, 0, 0})
    ->Args({32, 0, 0})
    ->Args({16, 1, 0})
    ->Args({16, 0, 4})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
