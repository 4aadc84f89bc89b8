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
#include "exit_codes.hpp"
#include "model_flags.hpp"
#include "transcription_flags.hpp"

namespace dockplan::apps {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct MotionArgs {
  ModelFlags model;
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

// The solver checks its input in SI under its own names (qf[0], limits.jerk[0]); a person typed
// flags, in degrees unless --rad, counting joints from 1. These checks come first and speak the
// flags' words: `--to[1] (slew) = 200°, outside [-150°, 150°]`.
class FlagChecks {
 public:
  FlagChecks(const solver::KinematicChain& chain, bool radians) : chain_(chain), radians_(radians) {}

  // value (SI) of joint i as typed, with its unit; per: "" (position), "/s", "/s²", "/s³".
  std::string shown(int i, double si, const char* per) const {
    const bool degrees = !radians_ && !chain_.joint(i).is_prismatic();
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%g%s%s", degrees ? si / kDegree : si,
                  degrees ? "°" : chain_.joint(i).is_prismatic() ? " m" : " rad", per);
    return buffer;
  }
  std::string label(const char* flag, int i) const {
    return std::string(flag) + "[" + std::to_string(i + 1) + "] (" + chain_.joint(i).name + ")";
  }
  std::string range(int i, double lower, double upper, const char* per) const {
    return "[" + shown(i, lower, per) + ", " + shown(i, upper, per) + "]";
  }

  void positions(const solver::JointVector& q, const char* flag) const {
    for (int i = 0; i < chain_.dof(); ++i) {
      const solver::JointLimits& l = chain_.joint(i).limits;
      if (!std::isfinite(q[i])) fail(label(flag, i) + " = " + shown(i, q[i], "") + ": must be finite");
      if (q[i] < l.lower || q[i] > l.upper) {
        fail(label(flag, i) + " = " + shown(i, q[i], "") + ", outside " + range(i, l.lower, l.upper, ""));
      }
    }
  }
  // A moving joint must be within its velocity limit and able to stop within its position limits.
  void velocities(const solver::JointVector& v, const solver::JointVector& q0) const {
    for (int i = 0; i < chain_.dof(); ++i) {
      const solver::JointLimits& l = chain_.joint(i).limits;
      if (!std::isfinite(v[i])) fail(label("--v0", i) + " = " + shown(i, v[i], "/s") + ": must be finite");
      if (std::abs(v[i]) > l.velocity) {
        fail(label("--v0", i) + " = " + shown(i, v[i], "/s") + ", outside " +
             range(i, -l.velocity, l.velocity, "/s") + " (the velocity limit)");
      }
      const double stop = q0[i] + v[i] * std::abs(v[i]) / (2.0 * l.acceleration);
      if (stop < l.lower || stop > l.upper) {
        fail(label("--v0", i) + " = " + shown(i, v[i], "/s") + ": braking at " +
             shown(i, l.acceleration, "/s²") + " from " + label("--from", i) + " = " + shown(i, q0[i], "") +
             " stops at " + shown(i, stop, "") + ", outside " + range(i, l.lower, l.upper, ""));
      }
    }
  }
  void jerks(const solver::JointVector& j) const {
    for (int i = 0; i < chain_.dof(); ++i) {
      if (!(std::isfinite(j[i]) && j[i] > 0.0)) {
        fail(label("--jerk", i) + " = " + shown(i, j[i], "/s³") + ": must be finite and > 0");
      }
    }
  }

 private:
  [[noreturn]] static void fail(const std::string& what) { throw std::invalid_argument(what); }
  const solver::KinematicChain& chain_;
  bool radians_;
};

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
  const auto chain = args.model.chain();
  const FlagChecks checks(chain, args.radians);
  solver::MotionInput input;
  input.q0 = to_si(args.from, chain, args.radians, "--from");
  checks.positions(input.q0, "--from");
  input.qf = to_si(args.to, chain, args.radians, "--to");
  checks.positions(input.qf, "--to");
  if (!args.v0.empty()) {
    input.v0 = to_si(args.v0, chain, args.radians, "--v0");
    checks.velocities(input.v0, input.q0);
  }
  if (!(args.sample_period_s > 0.0)) {
    throw std::invalid_argument("--period = " + std::to_string(args.sample_period_s) + ": must be > 0 s");
  }

  solver::MotionLimits limits = solver::MotionLimits::FromChain(chain);
  if (!args.jerk.empty()) {
    const solver::JointVector jerk = to_si(args.jerk, chain, args.radians, "--jerk");
    checks.jerks(jerk);
    if (args.transcription.formulation != "condensed") {
      throw std::invalid_argument("--jerk needs --formulation condensed (jerk limits are transcribed "
                                  "only there); drop --formulation " + args.transcription.formulation +
                                  " or --jerk");
    }
    limits = limits.WithJerk(jerk);
  }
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
  return result == solver::MotionResult::kOk && limits_ok ? kExitOk : kExitNo;
}

}  // namespace

Command add_motion_command(CLI::App& app) {
  auto args = std::make_shared<MotionArgs>();
  CLI::App* sub = app.add_subcommand(
      "motion", "Time-optimal joint motion: analytic synchronized profile vs Ipopt transcription");
  add_model_flags(sub, &args->model, "URDF of the arm");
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
