// Forward kinematics and Jacobian of the reference arm, per call.

#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace {

using dockplan::solver::JointVector;
using dockplan::solver::KinematicChain;

const KinematicChain& chain() {
  static const KinematicChain c =
      KinematicChain::FromUrdfFile(std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf");
  return c;
}

// 1024 random configurations within limits, cycled so branch prediction sees varied inputs.
const std::vector<JointVector>& configurations() {
  static const std::vector<JointVector> qs = [] {
    std::mt19937_64 rng(42);
    std::vector<JointVector> out;
    for (int k = 0; k < 1024; ++k) {
      JointVector q(chain().dof());
      for (int i = 0; i < chain().dof(); ++i) {
        q[i] = std::uniform_real_distribution<double>(chain().joint(i).limits.lower,
                                                      chain().joint(i).limits.upper)(rng);
      }
      out.push_back(q);
    }
    return out;
  }();
  return qs;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const auto& qs = configurations();
  std::size_t k = 0;
  for (auto _ : state) {
    auto pose = chain().tip_pose(qs[k++ & 1023].data());
    benchmark::DoNotOptimize(pose);
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_Jacobian(benchmark::State& state) {
  const auto& qs = configurations();
  dockplan::solver::Jacobian J;
  std::size_t k = 0;
  for (auto _ : state) {
    chain().jacobian(qs[k++ & 1023].data(), &J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_Jacobian);

// FK on Ceres Jets: what autodiff through the templated FK costs (position and rotation).
void BM_ForwardKinematicsJet(benchmark::State& state) {
  using Jet = ceres::Jet<double, 5>;
  const auto& qs = configurations();
  std::size_t k = 0;
  Jet q[5];
  for (auto _ : state) {
    const JointVector& qd = qs[k++ & 1023];
    for (int i = 0; i < 5; ++i) q[i] = Jet(qd[i], i);
    auto pose = chain().tip_pose(q);
    benchmark::DoNotOptimize(pose);
  }
}
BENCHMARK(BM_ForwardKinematicsJet);

}  // namespace

BENCHMARK_MAIN();
