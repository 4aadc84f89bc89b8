// dockplan motion: time-optimal joint motion between two configurations: the analytic synchronized
// profile and the Ipopt transcription side by side, their limit checks, and the sampled trajectory.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "dockplan/solver/motion/time_optimal_motion.hpp"
#include "model_paths.hpp"
#include "transcription_flags.hpp"

namespace dockplan::apps {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct MotionArgs {
  std::string model = default_model();
  std::vector<double> from, to, v0, jerk;
  bool radians = false;
  TranscriptionFlags transcription;
  double sample_period_s = 0.01;
  bool json = false;
  std::string csv;
};

// Joint values from the command line into SI: degrees (deg/s) unless --rad; prismatic joints
// are always in m (m/s).
solver::JointVector to_si(const std::vector<double>& values, const solver::KinematicChain& chain,
                          bool radians, const char* flag) {
  if (static_cast<int>(values.size()) != chain.dof()) {
    throw std::invalid_argument(std::string(flag) + ": " + std::to_string(values.size()) +
                                " values given, the chain has " + std::to_string(chain.dof()) +
                                " joints");
  }
  solver::JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double scale = radians || chain.joint(i).is_prismatic() ? 1.0 : kDegree;
    q[i] = values[static_cast<std::size_t>(i)] * scale;
  }
  return q;
}

void write_csv(const std::string& path, const solver::KinematicChain& chain,
               const solver::JointTrajectory& trajectory, double period) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("--csv " + path + ": cannot open for writing");
  out << "t_s";
  for (const char* kind : {"q", "qd", "qdd"}) {
    for (const solver::Joint& j : chain.joints()) {
      const std::string unit = j.is_prismatic() ? "m" : "rad";
      const std::string suffix = std::string(kind) == "q" ? unit
                                 : std::string(kind) == "qd" ? unit + "ps"
                                                             : unit + "ps2";
      out << "," << kind << "_" << j.name << "_" << suffix;
    }
  }
  out << "\n";
  const int n = chain.dof();
  solver::JointVector q(n), v(n), a(n);
  const long count = std::lround(std::ceil(trajectory.duration() / period));
  for (long s = 0; s <= count; ++s) {
    const double t = std::min(static_cast<double>(s) * period, trajectory.duration());
    trajectory.sample(t, q.data(), v.data(), a.data());
    char line[64];
    std::snprintf(line, sizeof line, "%.6f", t);
    out << line;
    for (const solver::JointVector* x : {&q, &v, &a}) {
      for (int i = 0; i < n; ++i) {
        std::snprintf(line, sizeof line, ",%.9g", (*x)[i]);
        out << line;
      }
    }
    out << "\n";
  }
}

nlohmann::json limits_json(const solver::LimitCheck& check) {
  return {{"ok", check.ok},
          {"velocity_ratio", check.velocity_ratio},
          {"acceleration_ratio", check.acceleration_ratio},
          {"jerk_ratio", check.jerk_ratio},
          {"position_margin", check.position_margin},
          {"violation", check.violation}};
}

int run(const MotionArgs& args) {
  const auto chain = solver::KinematicChain::FromUrdfFile(args.model);
  solver::MotionInput input;
  input.q0 = to_si(args.from, chain, args.radians, "--from");
  input.qf = to_si(args.to, chain, args.radians, "--to");
  if (!args.v0.empty()) input.v0 = to_si(args.v0, chain, args.radians, "--v0");
  if (!(args.sample_period_s > 0.0)) throw std::invalid_argument("--period must be > 0 s");

  solver::MotionLimits limits = solver::MotionLimits::FromChain(chain);
  if (!args.jerk.empty()) limits = limits.WithJerk(to_si(args.jerk, chain, args.radians, "--jerk"));
  solver::SynchronizedProfile profile;
  std::string message;
  if (solver::synchronized_profile(limits, input, &profile, &message) != solver::MotionResult::kOk) {
    throw std::invalid_argument(message);
  }
  const solver::LimitCheck analytic_check =
      solver::check_limits(limits, solver::JointTrajectory::FromProfile(profile));

  solver::TimeOptimalOptions options = args.transcription.options();
  solver::TimeOptimalMotion motion(limits, options);
  solver::MotionOutput output;
  const solver::MotionResult result = motion.solve(input, &output);
  if (result == solver::MotionResult::kInvalidInput) throw std::invalid_argument(output.message);
  const bool limits_ok = output.limits.ok && analytic_check.ok;
  if (!args.csv.empty() && result == solver::MotionResult::kOk) {
    write_csv(args.csv, chain, output.trajectory, args.sample_period_s);
  }

  if (args.json) {
    nlohmann::json out = {{"model", chain.model_name()},
                          {"result", std::string(solver::to_string(result))},
                          {"message", output.message},
                          {"t_analytic_s", profile.duration()},
                          {"t_ipopt_s", output.duration_s},
                          {"gap", (output.duration_s - profile.duration()) / profile.duration()},
                          {"solve_ms", output.solve_ms},
                          {"iterations", output.iterations},
                          {"solves", output.solves},
                          {"formulation", args.transcription.formulation},
                          {"segments", output.trajectory.segments()},
                          {"limiting_joint", chain.joint(profile.limiting_joint()).name},
                          {"limits_ok", limits_ok},
                          {"limits_analytic", limits_json(analytic_check)},
                          {"limits_ipopt", limits_json(output.limits)}};
    if (!args.csv.empty()) out["csv"] = args.csv;
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("model %s, %d joints; limiting joint %s\n", chain.model_name().c_str(), chain.dof(),
                chain.joint(profile.limiting_joint()).name.c_str());
    std::printf("T analytic (synchronized): %.6f s\n", profile.duration());
    std::printf("T Ipopt:                   %.6f s  (%s, %d iterations, %d segments, %.3f ms)\n",
                output.duration_s, std::string(solver::to_string(result)).c_str(),
                output.iterations, output.trajectory.segments(), output.solve_ms);
    std::printf("limits: %s (Ipopt: velocity %.6f, acceleration %.6f of the limit; analytic %s)\n",
                limits_ok ? "ok" : "VIOLATED", output.limits.velocity_ratio,
                output.limits.acceleration_ratio, analytic_check.ok ? "ok" : "VIOLATED");
    if (!output.message.empty()) std::printf("note: %s\n", output.message.c_str());
    if (!args.csv.empty()) std::printf("trajectory: %s\n", args.csv.c_str());
  }
  return result == solver::MotionResult::kOk && limits_ok ? 0 : 2;
}

}  // namespace

Command add_motion_command(CLI::App& app) {
  auto args = std::make_shared<MotionArgs>();
  CLI::App* sub = app.add_subcommand(
      "motion", "Time-optimal joint motion: analytic synchronized profile vs Ipopt transcription");
  sub->add_option("--model", args->model, "URDF of the arm")->capture_default_str();
  sub->add_option("--from", args->from, "Start joint positions, deg (m for prismatic joints)")
      ->required();
  sub->add_option("--to", args->to, "Target joint positions, deg (m for prismatic joints)")
      ->required();
  sub->add_option("--v0", args->v0, "Start joint velocities, deg/s (m/s); default: at rest");
  sub->add_option("--jerk", args->jerk,
                  "Jerk limits, deg/s^3 (m/s^3); default: none. Piecewise-linear accelerations, "
                  "condensed formulation only");
  sub->add_flag("--rad", args->radians, "Read --from, --to, --v0 and --jerk in rad (rad/s, rad/s^3)");
  add_transcription_flags(sub, &args->transcription);
  sub->add_option("--period", args->sample_period_s, "CSV sample period, s")->capture_default_str();
  sub->add_flag("--json", args->json,
                "Print JSON: t_analytic_s, t_ipopt_s, solve_ms, limits_ok, limit details");
  sub->add_option("--csv", args->csv, "Write the Ipopt trajectory (t, q, qd, qdd in SI) as CSV");
  return {sub, [args]() { return run(*args); }};
}

}  // namespace dockplan::apps
