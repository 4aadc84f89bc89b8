#include "dockplan/solver/motion/time_optimal_motion.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "ipopt_application.hpp"
#include "motion/joint_transcription.hpp"

namespace dockplan::solver {
namespace {

JointVector or_zero(const JointVector& v, int n) {
  return v.size() == 0 ? JointVector(JointVector::Zero(n)) : v;
}

MotionResult fail(MotionOutput* output, MotionResult result, std::string message) {
  output->result = result;
  output->message = std::move(message);
  return result;
}

}  // namespace

TimeOptimalMotion::TimeOptimalMotion(MotionLimits limits, const TimeOptimalOptions& options)
    : limits_(std::move(limits)),
      options_(options),
      solver_(std::make_unique<internal::TranscriptionSolver>(internal::TranscriptionSolver::Settings{
          .tolerance = options.tolerance,
          .constraint_tolerance = options.constraint_tolerance,
          .max_iterations = options.max_iterations,
          .exact_hessian = true})) {
  if (options.segments < 1) throw std::invalid_argument("segments must be >= 1");
}

TimeOptimalMotion::~TimeOptimalMotion() = default;
TimeOptimalMotion::TimeOptimalMotion(TimeOptimalMotion&&) noexcept = default;
TimeOptimalMotion& TimeOptimalMotion::operator=(TimeOptimalMotion&&) noexcept = default;

MotionResult TimeOptimalMotion::solve(const MotionInput& input, MotionOutput* output) {
  *output = MotionOutput{};
  std::string message;
  if (validate(limits_, input, &message) != MotionResult::kOk) {
    return fail(output, MotionResult::kInvalidInput, message);
  }
  const bool jerk_limited = limits_.jerk().size() != 0;
  if (jerk_limited && options_.formulation != Formulation::kCondensed) {
    return fail(output, MotionResult::kInvalidInput,
                "limits.jerk: jerk limits need formulation kCondensed");
  }
  const int n = limits_.dof();
  MotionInput to_rest{input.q0, or_zero(input.v0, n), input.qf, JointVector::Zero(n)};
  SynchronizedProfile profile;
  if (synchronized_profile(limits_, to_rest, &profile, &message) != MotionResult::kOk) {
    return fail(output, MotionResult::kInvalidInput, message);
  }
  output->analytic_s = profile.duration();
  const JointVector vf = or_zero(input.vf, n);
  if (profile.duration() == 0.0 && vf.isZero()) {
    // Already at rest on the target: the empty trajectory is the optimum, no solve needed.
    output->trajectory = JointTrajectory(Eigen::VectorXd::Zero(1), input.q0, to_rest.v0,
                                         Eigen::MatrixXd(n, 0));
    output->result = MotionResult::kOk;
    output->limits = check_limits(limits_, output->trajectory);
    return MotionResult::kOk;
  }

  internal::TranscriptionProblem problem;
  problem.limits = &limits_;
  // The jerk-free profile's switch times are not where a jerk-limited optimum switches, and its
  // short intervals would make steep jerk rows: with jerk limits the mesh is uniform.
  problem.fractions = options_.mesh == MeshPolicy::kUniform || jerk_limited
                          ? internal::uniform_fractions(options_.segments)
                          : internal::profile_fractions(profile, options_.segments);
  problem.limit_margin = options_.limit_margin;
  problem.q0 = input.q0;
  problem.v0 = to_rest.v0;
  problem.qf = input.qf;
  problem.vf = vf;
  problem.T_max = options_.max_duration_s;
  problem.condense = options_.formulation == Formulation::kCondensed;
  problem.jerk_limited = jerk_limited;
  internal::warm_start(profile, &problem);
  if (jerk_limited) {
    // The jerk-free profile, slowed down by the time its steepest acceleration ramp takes (a/j):
    // the same path with accelerations scaled by 1/s², nearer to what the jerk limits allow.
    double ramp = 0.0;
    for (int i = 0; i < n; ++i) ramp = std::max(ramp, limits_.acceleration()[i] / limits_.jerk()[i]);
    const double s = (problem.T_start + ramp) / problem.T_start;
    problem.T_start *= s;
    problem.v_start /= s;
  }

  const auto start = std::chrono::steady_clock::now();
  internal::TranscriptionSolution solution = solver_->solve(problem);
  output->solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  output->iterations = solution.iterations;
  output->solves = solution.solves;
  output->duration_s = solution.T;
  output->trajectory = std::move(solution.trajectory);
  output->limits = check_limits(limits_, output->trajectory);
  if (!solution.converged) {
    const auto status = static_cast<Ipopt::ApplicationReturnStatus>(solution.ipopt_status);
    return fail(output, MotionResult::kSolverFailed,
                "Ipopt did not converge: " + std::string(internal::ipopt_status_name(status)) +
                    " (status " + std::to_string(solution.ipopt_status) + ") after " +
                    std::to_string(solution.iterations) + " iterations");
  }
  JointVector q_end(n), v_end(n);
  output->trajectory.sample(output->trajectory.duration(), q_end.data(), v_end.data(), nullptr);
  const double miss = std::max((q_end - input.qf).cwiseAbs().maxCoeff(),
                               (v_end - vf).cwiseAbs().maxCoeff());
  if (miss > 1e-6) {
    std::string text = fmt::format("the solution ends {:.3g} away from the target state", miss);
    return fail(output, MotionResult::kSolverFailed, text);
  }
  if (!output->limits.ok) {
    return fail(output, MotionResult::kSolverFailed,
                "the solution leaves a limit: " + output->limits.violation);
  }
  output->result = MotionResult::kOk;
  return MotionResult::kOk;
}

}  // namespace dockplan::solver
