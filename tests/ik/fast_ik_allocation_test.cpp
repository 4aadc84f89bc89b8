// The fast IK path (Levenberg-Marquardt, then the walk along a redundant solution set) allocates
// nothing for arms of up to 7 joints: counted by replacing the global operator new in this binary.

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace {
std::atomic<long long> g_allocations{0};
thread_local bool t_counting = false;
}  // namespace

// The replaced pair below frees with std::free what it allocated with std::malloc; GCC sees an
// operator new result reach free() once gtest's code is inlined, a false alarm here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace dockplan::solver {
namespace {

struct Arm {
  std::string file;
  OrientationMode mode;
};

class FastIkAllocation : public ::testing::TestWithParam<Arm> {};

TEST_P(FastIkAllocation, NoHeapAllocationPerSolve) {
  const std::filesystem::path urdf = std::filesystem::path(DOCKPLAN_SOURCE_DIR) / "models" / GetParam().file;
  const KinematicChain chain = KinematicChain::FromUrdfFile(urdf);
  const Eigen::Vector3d p_DR = chain.X_R_fixed("base_link").translation();
  std::mt19937_64 rng(7);
  int converged = 0;
  long long allocations = 0;
  for (int k = 0; k < 50; ++k) {
    JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      const auto& l = chain.joint(i).limits;
      q[i] = std::uniform_real_distribution<double>(std::max(l.lower, -3.0), std::min(l.upper, 3.0))(rng);
    }
    const Eigen::Isometry3d X = chain.X_RT(q);
    const GraspedPath g = path_of_grasp(X.linear(), X.translation(), p_DR);
    if (std::abs(g.direction.d().z()) > 0.99) continue;
    const ApproachPath path(g.direction, g.u_m, g.v_m, p_DR);
    DockingPoseOptions options;
    options.mode = GetParam().mode;
    options.roll_rad = g.roll_rad;
    const DockingPoseSolver solver(chain, nullptr, options);
    JointVector seed = q;
    for (int i = 0; i < chain.dof(); ++i) seed[i] += 0.05;
    const long long before = g_allocations.load();
    t_counting = true;
    const auto pose = solver.solve_fast(path, seed);
    t_counting = false;
    allocations += g_allocations.load() - before;
    converged += pose.has_value() ? 1 : 0;
  }
  EXPECT_GT(converged, 0) << "no solve converged: the count says nothing";
  EXPECT_EQ(allocations, 0) << chain.dof() << " joints";
}

INSTANTIATE_TEST_SUITE_P(Arms, FastIkAllocation,
                         ::testing::Values(Arm{"hitl_4dof.urdf", OrientationMode::kAxis},
                                           Arm{"reference_5dof.urdf", OrientationMode::kFull},
                                           Arm{"industrial_6dof.urdf", OrientationMode::kFull},
                                           Arm{"rail_6dof.urdf", OrientationMode::kFull},
                                           Arm{"redundant_7dof.urdf", OrientationMode::kFull}),
                         [](const auto& arm) { return arm.param.file.substr(0, arm.param.file.find('.')); });

}  // namespace
}  // namespace dockplan::solver
