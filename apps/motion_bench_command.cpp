// dockplan motion-bench: measures time-optimal joint motion on random cases of one arm (fixed
// seed, one thread): the gap (T_ipopt − T*)/T* to the analytic synchronized profile, both solve
// times, and interception of drifting vehicles with its final TCP pose error.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dockplan/solver/motion/interception.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "dockplan/solver/motion/time_optimal_motion.hpp"
#include "latency_stats.hpp"
#include "model_paths.hpp"
#include "transcription_flags.hpp"

namespace dockplan::apps {
namespace {

struct BenchArgs {
  std::string model = default_model();
  int cases = 1000;
  int interception_cases = 100;
  TranscriptionFlags transcription;
  std::string arrival = "rest";
  double jerk_ratio = 0.0;
  double v0_fraction = 0.0;
  unsigned seed = 5;
  bool json = false;
};

#ifdef NDEBUG
constexpr const char* kBuild = "Release";
#else
constexpr const char* kBuild = "Debug (figures not representative)";
#endif

using Clock = std::chrono::steady_clock;

solver::JointVector random_configuration(const solver::MotionLimits& limits, double fraction,
                                         std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  solver::JointVector q(limits.dof());
  for (int i = 0; i < limits.dof(); ++i) {
    const double middle = 0.5 * (limits.lower()[i] + limits.upper()[i]);
    const double half = 0.5 * fraction * (limits.upper()[i] - limits.lower()[i]);
    q[i] = middle + (2.0 * unit(rng) - 1.0) * half;
  }
  return q;
}

// One analytic solve is far below the clock's resolution: time a batch and divide.
double analytic_ns(const solver::MotionLimits& limits, const solver::MotionInput& input,
                   solver::SynchronizedProfile* profile) {
  constexpr int kRepeats = 200;
  double sink = 0.0;
  const auto start = Clock::now();
  for (int r = 0; r < kRepeats; ++r) {
    solver::synchronized_profile(limits, input, profile);
    sink += profile->duration();
  }
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
  if (sink < 0.0) std::printf("impossible\n");  // keeps the loop from being optimised away
  return ns / kRepeats;
}

// CPU time of this thread, ms: on a shared machine wall time also counts other processes' turns.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct PointToPoint {
  std::vector<double> gaps, ipopt_ms, ipopt_cpu_ms, analytic, iterations;
  int resolves = 0;  // condensed: cases that needed a second solve with more rows
  int limits_ok = 0;
  int failures = 0;
};

PointToPoint bench_point_to_point(const BenchArgs& args, const solver::MotionLimits& limits) {
  solver::TimeOptimalOptions options = args.transcription.options();
  solver::MotionLimits motion_limits = limits;
  if (args.jerk_ratio > 0.0) motion_limits = limits.WithJerk(args.jerk_ratio * limits.acceleration());
  solver::TimeOptimalMotion motion(motion_limits, options);
  std::mt19937_64 rng(args.seed);
  PointToPoint out;
  for (int c = 0; c < args.cases; ++c) {
    solver::MotionInput input;
    input.q0 = random_configuration(limits, 1.0, rng);
    input.qf = random_configuration(limits, 1.0, rng);
    if (args.v0_fraction > 0.0) {
      // From a moving start: q0 in the central 70 % so that every joint can still brake.
      std::uniform_real_distribution<double> speed(-args.v0_fraction, args.v0_fraction);
      input.q0 = random_configuration(limits, 0.7, rng);
      input.v0 = solver::JointVector(limits.dof());
      for (int i = 0; i < limits.dof(); ++i) input.v0[i] = speed(rng) * limits.velocity()[i];
    }
    solver::SynchronizedProfile profile;
    out.analytic.push_back(analytic_ns(limits, input, &profile));
    solver::MotionOutput result;
    const double cpu_start = thread_cpu_ms();
    const solver::MotionResult code = motion.solve(input, &result);
    out.ipopt_cpu_ms.push_back(thread_cpu_ms() - cpu_start);
    if (code != solver::MotionResult::kOk) {
      ++out.failures;
      std::fprintf(stderr, "case %d: %s\n", c, result.message.c_str());
      continue;
    }
    out.gaps.push_back((result.duration_s - profile.duration()) / profile.duration());
    out.ipopt_ms.push_back(result.solve_ms);
    out.iterations.push_back(result.iterations);
    out.resolves += result.solves > 1 ? 1 : 0;
    out.limits_ok += result.limits.ok ? 1 : 0;
  }
  return out;
}

struct Interception {
  int successes = 0;
  int no_interception = 0;
  double position_error_max_m = 0.0;
  double orientation_error_max_rad = 0.0;
  double late_max_s = 0.0;
  double velocity_error_max_mps = 0.0;  // --arrival match: |v_TCP(T) − v_vehicle|  // T − the constructed docking time (> 0 would mean a missed earlier one)
  std::vector<double> ms;
};

// A vehicle built around a reachable docking pose: its grasp frame is the TCP frame at a random
// configuration, it approaches along its travel direction with a random sideways drift, and it
// is there some time after the arm could first arrive.
solver::InterceptionInput drifting_vehicle(const solver::KinematicChain& chain,
                                           const solver::MotionLimits& limits,
                                           std::mt19937_64& rng, double* t_dock) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const solver::JointVector q_dock = random_configuration(limits, 0.8, rng);
  const solver::TipPose<double> tcp = chain.tip_pose(q_dock.data());
  const Eigen::Matrix3d R_DB =
      tcp.R_RT * Eigen::AngleAxisd(-std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d velocity = (0.05 + 0.25 * unit(rng)) * R_DB.col(0) +
                                   (0.2 * unit(rng) - 0.1) * R_DB.col(1) +
                                   (0.2 * unit(rng) - 0.1) * R_DB.col(2);
  solver::InterceptionInput input;
  input.q0 = random_configuration(limits, 1.0, rng);
  solver::SynchronizedProfile profile;
  solver::synchronized_profile(limits, {input.q0, {}, q_dock, {}}, &profile);
  *t_dock = profile.duration() + 0.2 + 1.8 * unit(rng);
  input.vehicle = {tcp.p_RT - velocity * *t_dock, velocity, tcp.R_RT};
  input.horizon_s = *t_dock + 5.0;
  return input;
}

Interception bench_interception(const BenchArgs& args, const solver::KinematicChain& chain,
                                const solver::MotionLimits& limits) {
  solver::InterceptionOptions options;
  options.arrival = args.arrival == "match"  ? solver::ArrivalVelocity::kMatchVehicle
                    : args.arrival == "free" ? solver::ArrivalVelocity::kFree
                                             : solver::ArrivalVelocity::kRest;
  solver::InterceptionPlanner planner(chain, options);
  std::mt19937_64 rng(args.seed + 1);
  Interception out;
  for (int c = 0; c < args.interception_cases; ++c) {
    double t_dock = 0.0;
    const solver::InterceptionInput input = drifting_vehicle(chain, limits, rng, &t_dock);
    solver::InterceptionOutput result;
    const solver::MotionResult code = planner.plan(input, &result);
    out.ms.push_back(result.solve_ms);
    if (code == solver::MotionResult::kNoInterception) ++out.no_interception;
    if (code != solver::MotionResult::kOk) {
      std::fprintf(stderr, "interception case %d: %s\n", c, result.message.c_str());
      continue;
    }
    const bool accurate = result.position_error_m <= 1e-3 && result.orientation_error_rad <= 1e-3;
    out.successes += accurate && result.limits.ok ? 1 : 0;
    out.position_error_max_m = std::max(out.position_error_max_m, result.position_error_m);
    out.orientation_error_max_rad =
        std::max(out.orientation_error_max_rad, result.orientation_error_rad);
    out.late_max_s = std::max(out.late_max_s, result.T_s - t_dock);
    out.velocity_error_max_mps = std::max(out.velocity_error_max_mps, result.velocity_error_mps);
  }
  return out;
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
}
double min_of(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : *std::min_element(v.begin(), v.end());
}

int run(const BenchArgs& args) {
  if (args.cases < 1) throw std::invalid_argument("--cases must be >= 1");
  if (args.interception_cases < 0) throw std::invalid_argument("--interception-cases must be >= 0");
  const auto chain = solver::KinematicChain::FromUrdfFile(args.model);
  const solver::MotionLimits limits = solver::MotionLimits::FromChain(chain);
  const PointToPoint p2p = bench_point_to_point(args, limits);
  const Interception icp = bench_interception(args, chain, limits);
  nlohmann::json out = {
      {"model", chain.model_name()},
      {"build", kBuild},
      {"threads", 1},
      {"seed", args.seed},
      {"cases", args.cases},
      {"segments", args.transcription.segments},
      {"mesh", args.transcription.mesh},
      {"formulation", args.transcription.formulation},
      {"jerk_ratio", args.jerk_ratio},
      {"v0_fraction", args.v0_fraction},
      {"iterations_median", percentile(p2p.iterations, 50)},
      {"iterations_max", max_of(p2p.iterations)},
      {"resolves", p2p.resolves},
      {"failures", p2p.failures},
      {"limits_ok", p2p.limits_ok},
      {"gap_min", min_of(p2p.gaps)},
      {"gap_median", percentile(p2p.gaps, 50)},
      {"gap_p99", percentile(p2p.gaps, 99)},
      {"gap_max", max_of(p2p.gaps)},
      {"ipopt_median_ms", percentile(p2p.ipopt_ms, 50)},
      {"ipopt_p99_ms", percentile(p2p.ipopt_ms, 99)},
      {"ipopt_median_cpu_ms", percentile(p2p.ipopt_cpu_ms, 50)},
      {"ipopt_p99_cpu_ms", percentile(p2p.ipopt_cpu_ms, 99)},
      {"analytic_median_ns", percentile(p2p.analytic, 50)},
      {"analytic_p99_ns", percentile(p2p.analytic, 99)},
      {"interception",
       {{"cases", args.interception_cases},
        {"arrival", args.arrival},
        {"velocity_error_max_mps", icp.velocity_error_max_mps},
        {"successes", icp.successes},
        {"no_interception", icp.no_interception},
        {"position_error_max_m", icp.position_error_max_m},
        {"orientation_error_max_rad", icp.orientation_error_max_rad},
        {"late_max_s", icp.late_max_s},
        {"median_ms", percentile(icp.ms, 50)},
        {"p99_ms", percentile(icp.ms, 99)}}}};
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("motion-bench %s (%s build, 1 thread, seed %u)\n", chain.model_name().c_str(), kBuild,
              args.seed);
  std::printf("point-to-point, %d %s cases, %d segments (%s mesh, %s): %d failures, %d "
              "with limits ok\n", args.cases,
              args.v0_fraction > 0.0 ? "moving-start" : "rest-to-rest", args.transcription.segments,
              args.transcription.mesh.c_str(), args.transcription.formulation.c_str(), p2p.failures, p2p.limits_ok);
  std::printf("  Ipopt iterations: median %.0f  max %.0f; %d cases solved again with more "
              "rows\n", percentile(p2p.iterations, 50), max_of(p2p.iterations), p2p.resolves);
  std::printf("  gap (T_ipopt - T*)/T*: min %.3e  median %.3e  p99 %.3e  max %.3e\n",
              min_of(p2p.gaps), percentile(p2p.gaps, 50), percentile(p2p.gaps, 99),
              max_of(p2p.gaps));
  std::printf("  Ipopt solve:    median %.3f ms  p99 %.3f ms (thread CPU: median %.3f ms, p99 "
              "%.3f ms)\n", percentile(p2p.ipopt_ms, 50), percentile(p2p.ipopt_ms, 99),
              percentile(p2p.ipopt_cpu_ms, 50), percentile(p2p.ipopt_cpu_ms, 99));
  std::printf("  analytic solve: median %.1f ns  p99 %.1f ns\n", percentile(p2p.analytic, 50),
              percentile(p2p.analytic, 99));
  std::printf("interception, %d drifting-vehicle cases (arrival %s): %d within 1 mm / 1 mrad (%d "
              "without interception); max error %.3e m, %.3e rad, %.3e m/s; median %.1f ms, p99 "
              "%.1f ms\n", args.interception_cases, args.arrival.c_str(), icp.successes,
              icp.no_interception, icp.position_error_max_m, icp.orientation_error_max_rad,
              icp.velocity_error_max_mps, percentile(icp.ms, 50), percentile(icp.ms, 99));
  return 0;
}

}  // namespace

Command add_motion_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand(
      "motion-bench", "Measure time-optimal motion: gap to the analytic profile, solve times, "
                      "interception accuracy (Release build, one thread)");
  sub->add_option("--model", args->model, "URDF of the arm")->capture_default_str();
  sub->add_option("--cases", args->cases,
                  "Random point-to-point cases (rest to rest unless --v0-fraction)")
      ->capture_default_str();
  sub->add_option("--interception-cases", args->interception_cases,
                  "Random drifting-vehicle interception cases")
      ->capture_default_str();
  add_transcription_flags(sub, &args->transcription);
  sub->add_option("--arrival", args->arrival,
                  "Interception arrival: rest, free, or match (TCP moves with the vehicle)")
      ->check(CLI::IsMember({"rest", "free", "match"}))
      ->capture_default_str();
  sub->add_option("--jerk-ratio", args->jerk_ratio,
                  "Point-to-point jerk limit of each joint = this x its acceleration limit, 1/s "
                  "(0: none); the gap is then to the jerk-free T*, a lower bound")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--v0-fraction", args->v0_fraction,
                  "Point-to-point from a moving start: each joint's v0 uniform within this "
                  "fraction of its velocity limit (0: rest to rest)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  sub->add_flag("--json", args->json,
                "Print JSON: gap_median, gap_max, ipopt_median_ms, analytic_median_ns, ...");
  return {sub, [args]() { return run(*args); }};
}

}  // namespace dockplan::apps
