// Every Ipopt user at once from several threads: constrained IK solves (each batch on a thread of
// its own, which exits when done), dockability analyses (whose worker threads come and go) and
// time-optimal motion solves (a new planner per batch, so Ipopt applications are created and
// destroyed while others solve). Each gives exactly the answer the same work gives serially, and
// no two MUMPS calls are left unordered (mumps_call_monitor.cpp; under ThreadSanitizer, an
// unordered pair is reported as a data race).

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/motion/motion_input.hpp"
#include "dockplan/solver/motion/time_optimal_motion.hpp"
#include "../solver/reference_arm.hpp"
#include "mumps_call_monitor.hpp"

namespace dockplan {
namespace {

using solver::JointVector;
using testing::reference_chain;

// ---- constrained IK: paths whose grasp frame the TCP has at random configurations -----------

struct IkCase {
  solver::ApproachPath path;
  double roll_rad;
  JointVector seed;
};

std::vector<IkCase> ik_cases() {
  const Eigen::Vector3d p_DR = reference_chain().X_R_fixed("base_link").translation();
  std::mt19937_64 rng(41);
  std::vector<IkCase> cases;
  while (cases.size() < 6) {
    const JointVector q = testing::random_config(rng);
    const Eigen::Isometry3d X = reference_chain().X_RT(q);
    if (std::abs(X.linear()(2, 0)) > 0.99) continue;  // a vertical travel direction has no path
    const solver::GraspedPath g = solver::path_of_grasp(X.linear(), X.translation(), p_DR);
    cases.push_back({solver::ApproachPath(g.direction, g.u_m, g.v_m, p_DR), g.roll_rad,
                     q + JointVector::Constant(q.size(), 0.05)});
  }
  return cases;
}

// Each pose as text with every digit: "same answer" means the same bits.
std::string ik_answers(const std::vector<IkCase>& cases) {
  std::ostringstream out;
  out.precision(17);
  for (const IkCase& c : cases) {
    solver::DockingPoseOptions options;
    options.roll_rad = c.roll_rad;
    const solver::DockingPoseSolver solver(reference_chain(), nullptr, options);
    const std::optional<solver::DockingPose> pose = solver.solve_constrained(c.path, c.seed);
    if (!pose) {
      out << "none\n";
      continue;
    }
    out << pose->s_m << ' ' << pose->residual;
    for (int i = 0; i < pose->q.size(); ++i) out << ' ' << pose->q[i];
    out << '\n';
  }
  return out.str();
}

// ---- analysis: one direction of the quick study on a 5 x 5 grid, in axis mode (which runs
// constrained solves on every path's extra seeds), on two worker threads ----------------------

std::string analysis_answer() {
  static const planner::Study study = planner::parse_study(R"(
name: concurrency
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 1.2, step_m: 0.6}
d_th_m: 0.65
v_th_mps: 0.15
orientation_mode: axis
)",
                                                           "concurrency.yaml");
  planner::AnalysisOptions options;
  options.threads = 2;
  options.search.seed_spacing_m = 0.6;
  options.search.multistart_seeds = 4;
  std::ostringstream out;
  planner::write_analysis_json(planner::analyze(reference_chain(), nullptr, study, options), out);
  return out.str();
}

// ---- motion: rest-to-rest and moving-start solves in both transcriptions ---------------------

std::string motion_answers() {
  const solver::MotionLimits limits = solver::MotionLimits::FromChain(reference_chain());
  std::mt19937_64 rng(43);
  auto random_q = [&] {
    JointVector q(limits.dof());
    for (int i = 0; i < limits.dof(); ++i) {
      const double mid = 0.5 * (limits.lower()[i] + limits.upper()[i]);
      const double half = 0.25 * (limits.upper()[i] - limits.lower()[i]);
      q[i] = std::uniform_real_distribution<double>(mid - half, mid + half)(rng);
    }
    return q;
  };
  std::ostringstream out;
  out.precision(17);
  for (const solver::Formulation formulation :
       {solver::Formulation::kCondensed, solver::Formulation::kFullState}) {
    solver::TimeOptimalOptions options;
    options.formulation = formulation;
    solver::TimeOptimalMotion motion(limits, options);
    for (int k = 0; k < 3; ++k) {
      const solver::MotionInput input{random_q(), {}, random_q(), {}};
      solver::MotionOutput output;
      const solver::MotionResult result = motion.solve(input, &output);
      out << solver::to_string(result) << ' ' << output.duration_s << ' ' << output.iterations;
      JointVector q(limits.dof());
      for (int s = 0; s <= 4; ++s) {
        output.trajectory.sample(output.duration_s * s / 4, q.data(), nullptr, nullptr);
        for (int i = 0; i < q.size(); ++i) out << ' ' << q[i];
      }
      out << '\n';
    }
  }
  return out.str();
}

TEST(IpoptConcurrency, ConcurrentIkAnalysesAndMotionSolvesGiveTheSerialAnswers) {
  const std::vector<IkCase> cases = ik_cases();
  const testing::MumpsCalls before = testing::mumps_calls();
  const std::string ik = ik_answers(cases);
  const testing::MumpsCalls after_ik = testing::mumps_calls();
  const std::string analysis = analysis_answer();
  const testing::MumpsCalls after_analysis = testing::mumps_calls();
  const std::string motion = motion_answers();

  const testing::MumpsCalls after_motion = testing::mumps_calls();
  // IK and motion really run Ipopt (else this test would show nothing about it). The axis-mode
  // analysis of the 5-joint arm has more unknowns than docking conditions, so it calls Ipopt only
  // at seeding paths where LM found no pose, which may be none: it runs beside the Ipopt users as
  // the analysis threads, caches and continuation solves it brings.
  ASSERT_GT(after_ik.calls, before.calls);
  ASSERT_GE(after_analysis.calls, after_ik.calls);
  ASSERT_GT(after_motion.calls, after_analysis.calls);
  ASSERT_NE(ik.find_first_of("0123456789"), std::string::npos);

  // Four threads, each doing every kind of work in its own order, so that at any moment several
  // kinds run together; IK batches run on threads that exit when their batch is done.
  constexpr int kThreads = 4;
  constexpr int kRounds = 3;
  std::vector<std::vector<std::string>> mismatches(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int r = 0; r < kRounds; ++r) {
        switch ((t + r) % 3) {
          case 0: {
            std::string answer;
            std::thread([&] { answer = ik_answers(cases); }).join();
            if (answer != ik) mismatches[t].push_back("IK, round " + std::to_string(r) + ":\n" + answer);
            break;
          }
          case 1:
            if (analysis_answer() != analysis) {
              mismatches[t].push_back("analysis, round " + std::to_string(r));
            }
            break;
          default: {
            const std::string answer = motion_answers();
            if (answer != motion) {
              mismatches[t].push_back("motion, round " + std::to_string(r) + ":\n" + answer);
            }
            break;
          }
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  const testing::MumpsCalls end = testing::mumps_calls();

  for (int t = 0; t < kThreads; ++t) {
    for (const std::string& m : mismatches[t]) ADD_FAILURE() << "thread " << t << ": " << m;
  }
  EXPECT_EQ(end.overlaps, 0) << "MUMPS calls that began while another was running";
  // MUMPS instances were torn down while the threads ran (threads exiting, planners destroyed).
  EXPECT_GT(end.teardowns, after_motion.teardowns);
  std::printf("MUMPS calls: %ld serial, %ld concurrent, %ld teardowns concurrent\n",
              after_motion.calls - before.calls, end.calls - after_motion.calls,
              end.teardowns - after_motion.teardowns);
}

}  // namespace
}  // namespace dockplan
