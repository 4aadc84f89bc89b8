// dockplan ik-bench: success rate and solve time of docking-pose IK on random reachable targets,
// with KDL's ChainIkSolverPos_NR_JL on the same targets (as plain 6-D pose IK) as the peer.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "latency_stats.hpp"
#include "model_flags.hpp"

namespace dockplan::apps {
namespace {

using solver::JointVector;
using Clock = std::chrono::steady_clock;

struct BenchArgs {
  ModelFlags model;
  int samples = 10000;
  unsigned seed = 1;
  bool json = false;
  bool grid = false;
  int grid_stride = 1;
  std::string mode = "full";
};

// The per-path grid comparison: heading 180°, pitch 0°, full mode, no clearance, a 0.1 m grid
// over ±1.2 m. Per path: distinct poses of solve_all against a 64-seed Ipopt multi-start (the
// same Halton seeds, each solved by the constrained solver, de-duplicated the same way).
nlohmann::json grid_comparison(const solver::KinematicChain& chain, int stride) {
  solver::DockingPoseOptions options;
  const solver::DockingPoseSolver solver(chain, nullptr, options);
  const auto direction = solver::ApproachDirection::FromDegrees(180, 0);
  const Eigen::Vector3d p_DR = chain.X_R_fixed(reference_link_or_default(chain, {})).translation();
  int paths = 0, in_reach = 0, fewer = 0, ours_total = 0, ipopt_total = 0, more = 0;
  for (int i = -12; i <= 12; i += stride) {
    for (int j = -12; j <= 12; j += stride) {
      ++paths;
      const solver::ApproachPath path(direction, 0.1 * i, 0.1 * j, p_DR);
      if (solver.reach_check(path) == solver::NoPoseReason::kOutOfReach) continue;
      ++in_reach;
      const std::size_t ours = solver.solve_all(path).poses.size();
      std::vector<solver::DockingPose> ipopt;
      for (const JointVector& seed : solver.seeds()) {
        const auto pose = solver.solve_constrained(path, seed);
        if (!pose) continue;
        bool seen = false;
        for (const auto& p : ipopt) seen = seen || solver.same_pose(p.q, pose->q);
        if (!seen) ipopt.push_back(*pose);
      }
      ours_total += static_cast<int>(ours);
      ipopt_total += static_cast<int>(ipopt.size());
      fewer += ours < ipopt.size() ? 1 : 0;
      more += ours > ipopt.size() ? 1 : 0;
    }
    std::fprintf(stderr,
                 "ik-bench --grid: row %d of 25: %d paths in reach so far, poses ours %d, "
                 "ipopt64 %d, paths with fewer %d, more %d\n",
                 i + 13, in_reach, ours_total, ipopt_total, fewer, more);
  }
  return {{"grid_stride", stride},         {"grid_paths", paths},          {"grid_paths_in_reach", in_reach},
          {"grid_poses_ours", ours_total}, {"grid_poses_ipopt64", ipopt_total},
          {"grid_paths_fewer_than_ipopt64", fewer}, {"grid_paths_more_than_ipopt64", more}};
}

// One random reachable target: the configuration it came from and the path it defines.
struct Target {
  JointVector q_true;
  JointVector warm;
  solver::ApproachPath path;
  double roll_rad;
  Eigen::Isometry3d X_RT;
};

// Times one solver over all targets from one kind of start.
struct Series {
  std::vector<double> micros;
  int successes = 0;
  double rate(std::size_t n) const { return n ? static_cast<double>(successes) / static_cast<double>(n) : 0.0; }
};

template <typename Solve>
Series run_series(const std::vector<Target>& targets, Solve solve) {
  Series series;
  series.micros.reserve(targets.size());
  for (const Target& t : targets) {
    const auto start = Clock::now();
    const bool ok = solve(t);
    series.micros.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    series.successes += ok ? 1 : 0;
  }
  return series;
}

// KDL's chain of the same arm: a fixed segment for every X_PJ, a joint segment for every joint.
KDL::Chain to_kdl(const solver::KinematicChain& chain) {
  const auto frame = [](const Eigen::Isometry3d& X) {
    const Eigen::Matrix3d& R = X.linear();
    return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                    R(2, 1), R(2, 2)),
                      KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
  };
  KDL::Chain out;
  for (const solver::Joint& j : chain.joints()) {
    out.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), frame(j.X_PJ)));
    const KDL::Vector axis(j.axis.x(), j.axis.y(), j.axis.z());
    const KDL::Joint::JointType type = j.is_prismatic() ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
    out.addSegment(KDL::Segment(KDL::Joint(j.name, KDL::Vector::Zero(), axis, type)));
  }
  out.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), frame(chain.X_LT())));
  return out;
}

std::vector<Target> make_targets(const solver::KinematicChain& chain, const BenchArgs& args,
                                 int* skipped_vertical) {
  std::mt19937_64 rng(args.seed);
  std::uniform_real_distribution<double> perturb(-0.05, 0.05);
  const Eigen::Vector3d p_DR = chain.X_R_fixed(reference_link_or_default(chain, {})).translation();
  std::vector<Target> targets;
  *skipped_vertical = 0;
  while (static_cast<int>(targets.size()) < args.samples) {
    JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      const auto& l = chain.joint(i).limits;
      q[i] = std::uniform_real_distribution<double>(std::max(l.lower, -std::numbers::pi),
                                                    std::min(l.upper, std::numbers::pi))(rng);
    }
    JointVector warm = q;
    for (int i = 0; i < chain.dof(); ++i) warm[i] += perturb(rng);
    const Eigen::Isometry3d X = chain.X_RT(q);
    const Eigen::Vector3d d = -X.linear().col(0);  // the gripper faces the oncoming vehicle
    if (std::abs(d.z()) > std::sin(85.0 * std::numbers::pi / 180.0)) {
      ++*skipped_vertical;
      continue;
    }
    const solver::GraspedPath g = solver::path_of_grasp(X.linear(), X.translation(), p_DR);
    targets.push_back({q, warm, solver::ApproachPath(g.direction, g.u_m, g.v_m, p_DR), g.roll_rad, X});
  }
  return targets;
}

nlohmann::json series_json(const Series& s, std::size_t n) {
  return {{"success_rate", s.rate(n)},
          {"median_us", percentile(s.micros, 50)},
          {"p99_us", percentile(s.micros, 99)}};
}

int run_bench(const BenchArgs& args) {
  if (args.samples < 1 && !(args.grid && args.samples == 0)) {
    throw std::invalid_argument("--samples must be >= 1 (0 only with --grid), got " +
                                std::to_string(args.samples));
  }
  const auto chain = args.model.chain();
  if (args.samples == 0) {
    const nlohmann::json grid = grid_comparison(chain, args.grid_stride);
    std::cout << grid.dump(2) << "\n";
    return 0;
  }
  int skipped = 0;
  const std::vector<Target> targets = make_targets(chain, args, &skipped);
  const std::size_t n = targets.size();
  JointVector mid(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const auto& l = chain.joint(i).limits;
    mid[i] = std::isfinite(l.lower) ? 0.5 * (l.lower + l.upper) : 0.0;
  }
  // Solvers per roll: the grasp frame depends on the target's roll, so each target gets the
  // options it needs; construction is outside the timed region.
  const auto solver_for = [&](const Target& t) {
    solver::DockingPoseOptions options;
    options.mode = args.mode == "axis" ? solver::OrientationMode::kAxis : solver::OrientationMode::kFull;
    options.roll_rad = t.roll_rad;
    options.seeds = 64;
    return solver::DockingPoseSolver(chain, nullptr, options);
  };
  std::vector<solver::DockingPoseSolver> solvers;
  solvers.reserve(n);
  for (const Target& t : targets) solvers.push_back(solver_for(t));
  const auto index = [&](const Target& t) { return static_cast<std::size_t>(&t - targets.data()); };

  std::fprintf(stderr, "ik-bench: %zu targets (%d near-vertical skipped); fast...\n", n, skipped);
  const Series fast_cold = run_series(targets, [&](const Target& t) { return solvers[index(t)].solve_fast(t.path, mid).has_value(); });
  const Series fast_warm = run_series(targets, [&](const Target& t) { return solvers[index(t)].solve_fast(t.path, t.warm).has_value(); });
  std::fprintf(stderr, "ik-bench: constrained (Ipopt)...\n");
  const Series ipopt_cold = run_series(targets, [&](const Target& t) { return solvers[index(t)].solve_constrained(t.path, mid).has_value(); });
  const Series ipopt_warm = run_series(targets, [&](const Target& t) { return solvers[index(t)].solve_constrained(t.path, t.warm).has_value(); });
  std::fprintf(stderr, "ik-bench: pipeline...\n");
  const Series pipe_cold = run_series(targets, [&](const Target& t) { return solvers[index(t)].solve_one(t.path, mid).has_value(); });
  const Series pipe_warm = run_series(targets, [&](const Target& t) { return solvers[index(t)].solve_one(t.path, t.warm).has_value(); });

  std::fprintf(stderr, "ik-bench: KDL ChainIkSolverPos_NR_JL...\n");
  const KDL::Chain kdl_chain = to_kdl(chain);
  KDL::JntArray lower(chain.dof()), upper(chain.dof()), kdl_seed(chain.dof()), kdl_out(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    lower(i) = chain.joint(i).limits.lower;
    upper(i) = chain.joint(i).limits.upper;
    kdl_seed(i) = mid[i];
  }
  KDL::ChainFkSolverPos_recursive kdl_fk(kdl_chain);
  KDL::ChainIkSolverVel_pinv kdl_vel(kdl_chain);
  KDL::ChainIkSolverPos_NR_JL kdl_ik(kdl_chain, lower, upper, kdl_fk, kdl_vel, 100, 1e-6);
  const Series kdl = run_series(targets, [&](const Target& t) {
    const Eigen::Matrix3d& R = t.X_RT.linear();
    const KDL::Frame goal(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2),
                                        R(2, 0), R(2, 1), R(2, 2)),
                          KDL::Vector(t.X_RT.translation().x(), t.X_RT.translation().y(),
                                      t.X_RT.translation().z()));
    return kdl_ik.CartToJnt(kdl_seed, goal, kdl_out) >= 0;
  });

  nlohmann::json out = {
      {"model", chain.model_name()},
      {"samples", n},
      {"skipped_vertical", skipped},
      {"seed", args.seed},
      {"collision_checking", false},
      {"mode", args.mode},
      {"fast", {{"cold", series_json(fast_cold, n)}, {"warm", series_json(fast_warm, n)}}},
      {"constrained", {{"cold", series_json(ipopt_cold, n)}, {"warm", series_json(ipopt_warm, n)}}},
      {"pipeline", {{"cold", series_json(pipe_cold, n)}, {"warm", series_json(pipe_warm, n)}}},
      {"success_rate_cold", pipe_cold.rate(n)},
      {"success_rate_warm", pipe_warm.rate(n)},
      {"median_us_cold", percentile(pipe_cold.micros, 50)},
      {"median_us_warm", percentile(pipe_warm.micros, 50)},
      {"p99_us_cold", percentile(pipe_cold.micros, 99)},
      {"p99_us_warm", percentile(pipe_warm.micros, 99)},
      {"kdl_success_rate", kdl.rate(n)},
      {"kdl_median_us", percentile(kdl.micros, 50)},
      {"kdl_p99_us", percentile(kdl.micros, 99)}};
  if (args.grid) out.update(grid_comparison(chain, args.grid_stride));
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("ik-bench: %s, %zu targets (%d within 5 deg of vertical skipped), seed %u, mode %s, one thread\n",
              chain.model_name().c_str(), n, skipped, args.seed, args.mode.c_str());
  std::printf("  %-28s %9s %12s %12s\n", "solver / start", "success", "median [us]", "p99 [us]");
  const auto row = [n](const char* name, const Series& s) {
    std::printf("  %-28s %8.2f%% %12.1f %12.1f\n", name, 100.0 * s.rate(n), percentile(s.micros, 50),
                percentile(s.micros, 99));
  };
  row("fast (LM) cold", fast_cold);
  row("fast (LM) warm", fast_warm);
  row("constrained (Ipopt) cold", ipopt_cold);
  row("constrained (Ipopt) warm", ipopt_warm);
  row("pipeline cold", pipe_cold);
  row("pipeline warm", pipe_warm);
  row("KDL NR_JL cold (6-D, s fixed)", kdl);
  if (args.grid) {
    std::printf("grid 0.1 m over +-1.2 m, heading 180, pitch 0: %d paths in reach; poses: ours %d, "
                "64-seed Ipopt %d; paths where ours found fewer: %d, more: %d\n",
                out["grid_paths_in_reach"].get<int>(), out["grid_poses_ours"].get<int>(),
                out["grid_poses_ipopt64"].get<int>(), out["grid_paths_fewer_than_ipopt64"].get<int>(),
                out["grid_paths_more_than_ipopt64"].get<int>());
  }
  return 0;
}

}  // namespace

Command add_ik_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("ik-bench", "Docking-pose IK success and speed vs KDL");
  add_model_flags(sub, &args->model, "URDF of the arm");
  sub->add_option("--samples", args->samples, "Random targets")->capture_default_str();
  sub->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  sub->add_flag("--grid", args->grid,
                "Also compare distinct poses per path with a 64-seed Ipopt multi-start on the 0.1 m "
                "grid of heading 180, pitch 0 (slow: minutes)");
  sub->add_option("--grid-stride", args->grid_stride,
                  "With --grid: every K-th path of the grid in u and v (K = 2: a 0.2 m sample)")
      ->check(CLI::Range(1, 12))
      ->capture_default_str();
  sub->add_option("--mode", args->mode,
                  "Orientation mode of the targets: full (3 rotations) or axis (roll free; arms with "
                  "fewer than 5 joints); KDL always solves the full 6-D pose")
      ->check(CLI::IsMember({"full", "axis"}))
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print JSON");
  return {sub, [args] { return run_bench(*args); }};
}

}  // namespace dockplan::apps
