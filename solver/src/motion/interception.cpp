#include "dockplan/solver/motion/interception.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "ik/docking_pose_fast.hpp"
#include "ik/docking_residual.hpp"
#include "motion/joint_transcription.hpp"

namespace dockplan::solver {
namespace {

// Below this speed (m/s) the path has no direction to parametrise; a still vehicle is a docking
// pose IK plus a point-to-point motion.
constexpr double kMinSpeed = 1e-6;

// A docking pose on the path: joint positions and the time the grasp point is there.
struct Candidate {
  JointVector q;
  double t_s = 0.0;
};

// The path as the IK's docking target: the line p0 + s·v̂ (s in m, so s = |v|·t) with the grasp
// frame as orientation target, in full mode.
internal::DockingTarget target_of(const VehicleMotion& vehicle) {
  const double speed = vehicle.v_mps.norm();
  return {vehicle.p0_m, vehicle.v_mps / speed, vehicle.R_DG, OrientationMode::kFull};
}

// d/dq of J_v(q) q̇ (3 x n, column-major), exact from the geometric Jacobian's columns: with ω_k
// the angular column of joint k (zero for a prismatic joint), ∂J_v,i/∂q_k = ω_k × J_v,i for
// k <= i (joint k turns everything after it) and ω_i × J_v,k for k > i (joint k moves the tip).
void linear_velocity_derivative(const Jacobian& J, const double* v, int n, double* out) {
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d column = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d = k <= i ? Eigen::Vector3d(J.col(k).tail<3>().cross(J.col(i).head<3>()))
                                       : Eigen::Vector3d(J.col(i).tail<3>().cross(J.col(k).head<3>()));
      column += v[i] * d;
    }
    for (int r = 0; r < 3; ++r) out[r * n + k] = column[r];
  }
}

// Equality rows on the final knot: the docking residual at (q_N, s = |v|·T), and with velocity
// matching also J_v(q_N) q̇_N − v_vehicle.
class DockingTerminal final : public internal::TerminalConstraint {
 public:
  DockingTerminal(const KinematicChain& chain, const VehicleMotion& vehicle, bool match_velocity)
      : chain_(chain), target_(target_of(vehicle)), speed_(vehicle.v_mps.norm()),
        v_vehicle_(vehicle.v_mps), match_velocity_(match_velocity) {}

  int rows() const override { return internal::kDockingResiduals + (match_velocity_ ? 3 : 0); }
  void bounds(double* lower, double* upper) const override {
    std::fill(lower, lower + rows(), 0.0);
    std::fill(upper, upper + rows(), 0.0);
  }
  void evaluate(const double* q, const double* v, double T, double* g) const override {
    const JointVector x = point(q, T);
    internal::docking_residual(chain_, target_, x.data(), g, nullptr);
    if (!match_velocity_) return;
    Jacobian J;
    chain_.jacobian(q, &J);
    const int n = chain_.dof();
    const Eigen::Vector3d tcp = J.topRows<3>() * Eigen::Map<const Eigen::VectorXd>(v, n);
    for (int r = 0; r < 3; ++r) g[internal::kDockingResiduals + r] = tcp[r] - v_vehicle_[r];
  }
  void jacobian(const double* q, const double* v, double T, double* dq, double* dv,
                double* dT) const override {
    const int n = chain_.dof();
    const JointVector x = point(q, T);
    double r[internal::kDockingResiduals];
    Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof + 1> J(6, n + 1);
    internal::docking_residual(chain_, target_, x.data(), r, J.data());
    for (int row = 0; row < 6; ++row) {
      for (int i = 0; i < n; ++i) {
        dq[row * n + i] = J(row, i);
        dv[row * n + i] = 0.0;
      }
      dT[row] = speed_ * J(row, n);
    }
    if (!match_velocity_) return;
    Jacobian G;
    chain_.jacobian(q, &G);
    constexpr int r0 = internal::kDockingResiduals;
    linear_velocity_derivative(G, v, n, dq + r0 * n);
    for (int row = 0; row < 3; ++row) {
      for (int i = 0; i < n; ++i) dv[(r0 + row) * n + i] = G(row, i);
      dT[r0 + row] = 0.0;
    }
  }

 private:
  JointVector point(const double* q, double T) const {
    const int n = chain_.dof();
    JointVector x(n + 1);
    for (int i = 0; i < n; ++i) x[i] = q[i];
    x[n] = speed_ * T;
    return x;
  }

  const KinematicChain& chain_;
  internal::DockingTarget target_;
  double speed_;
  Eigen::Vector3d v_vehicle_;
  bool match_velocity_;
};

double rotation_angle(const Eigen::Matrix3d& R_DG, const Eigen::Matrix3d& R) {
  const Eigen::Matrix3d E = R_DG.transpose() * R;
  const Eigen::Vector3d v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (E.trace() - 1.0));
}

MotionResult fail(InterceptionOutput* out, MotionResult result, std::string message) {
  out->result = result;
  out->message = std::move(message);
  return result;
}

MotionResult validate_vehicle(const InterceptionInput& input, std::string* message) {
  const VehicleMotion& v = input.vehicle;
  const auto bad = [message](const std::string& text) {
    *message = text;
    return MotionResult::kInvalidInput;
  };
  if (!v.p0_m.allFinite()) return bad("vehicle.p0_m: must be finite");
  if (!v.v_mps.allFinite()) return bad("vehicle.v_mps: must be finite");
  if (!v.R_DG.allFinite() ||
      (v.R_DG.transpose() * v.R_DG - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      v.R_DG.determinant() < 0.0) {
    return bad("vehicle.R_DG: must be a rotation matrix");
  }
  if (v.v_mps.norm() < kMinSpeed) {
    std::string text;
    text = fmt::format(
                  "vehicle.v_mps: speed {:g} m/s is below {:g} m/s; a still vehicle needs the docking "
                  "pose IK and a point-to-point motion", v.v_mps.norm(), kMinSpeed);
    return bad(text);
  }
  if (!std::isfinite(input.horizon_s) || input.horizon_s <= 0.0) {
    return bad("horizon_s = " + std::to_string(input.horizon_s) + ": must be finite and > 0 s");
  }
  return MotionResult::kOk;
}

// Docking poses along the path within [0, horizon], from q0 and the IK's deterministic seeds,
// earliest first, without duplicates.
std::vector<Candidate> find_candidates(const KinematicChain& chain, const DockingPoseSolver& poses,
                                       const InterceptionInput& input) {
  const DockingPoseOptions& ik = poses.options();
  const internal::DockingTarget target = target_of(input.vehicle);
  const double speed = input.vehicle.v_mps.norm();
  std::vector<JointVector> seeds{input.q0};
  seeds.insert(seeds.end(), poses.seeds().begin(), poses.seeds().end());
  const JointVector weights = chain.velocity_limits().cwiseInverse();
  std::vector<Candidate> found;
  for (const JointVector& seed : seeds) {
    internal::FastSolve s = internal::solve_docking_lm(chain, target, seed, input.q0, weights, ik);
    if (!s.converged) continue;
    poses.wrap_into_limits(&s.q);
    if (!chain.within_limits(s.q)) continue;
    // The residual's orientation rows also vanish at half-turn flips: check the true angle.
    if (rotation_angle(input.vehicle.R_DG, chain.tip_pose(s.q.data()).R_RT) > 1e-6) continue;
    const double t = s.s / speed;
    if (t < 0.0 || t > input.horizon_s) continue;
    const bool known = std::any_of(found.begin(), found.end(), [&](const Candidate& c) {
      return poses.same_pose(c.q, s.q);
    });
    if (!known) found.push_back({s.q, t});
  }
  std::sort(found.begin(), found.end(),
            [](const Candidate& a, const Candidate& b) { return a.t_s < b.t_s; });
  return found;
}

}  // namespace

InterceptionPlanner::InterceptionPlanner(const KinematicChain& chain,
                                         const InterceptionOptions& options)
    : chain_(chain),
      limits_(MotionLimits::FromChain(chain)),
      options_(options),
      solver_(std::make_unique<internal::TranscriptionSolver>(internal::TranscriptionSolver::Settings{
          .tolerance = options.tolerance,
          .constraint_tolerance = 1e-10,
          .max_iterations = options.max_iterations,
          .exact_hessian = true})) {
  if (options.segments < 1) throw std::invalid_argument("segments must be >= 1");
  if (options.seeds < 0) throw std::invalid_argument("seeds must be >= 0");
  DockingPoseOptions ik;
  ik.seeds = options.seeds;
  poses_ = std::make_unique<DockingPoseSolver>(chain, nullptr, ik);
}

InterceptionPlanner::~InterceptionPlanner() = default;
InterceptionPlanner::InterceptionPlanner(InterceptionPlanner&&) noexcept = default;

MotionResult InterceptionPlanner::plan(const InterceptionInput& input, InterceptionOutput* out) {
  const auto start = std::chrono::steady_clock::now();
  *out = InterceptionOutput{};
  std::string message;
  const int n = chain_.dof();
  if (validate_state(limits_, input.q0, "q0", 'q', &message) != MotionResult::kOk ||
      (input.v0.size() != 0 &&
       validate_state(limits_, input.v0, "v0", 'v', &message) != MotionResult::kOk) ||
      validate_vehicle(input, &message) != MotionResult::kOk) {
    return fail(out, MotionResult::kInvalidInput, message);
  }
  const JointVector v0 = input.v0.size() == 0 ? JointVector(JointVector::Zero(n)) : input.v0;
  const std::vector<Candidate> candidates = find_candidates(chain_, *poses_, input);
  out->candidates = static_cast<int>(candidates.size());
  const bool match_velocity = options_.arrival == ArrivalVelocity::kMatchVehicle;
  const DockingTerminal terminal(chain_, input.vehicle, match_velocity);
  double fastest_shortfall = std::numeric_limits<double>::infinity();
  int unsolved = 0;  // candidates the arm could reach in time but Ipopt did not verify
  for (const Candidate& c : candidates) {
    SynchronizedProfile profile;
    const MotionInput to_pose{input.q0, v0, c.q, JointVector::Zero(n)};
    if (synchronized_profile(limits_, to_pose, &profile, &message, c.t_s) != MotionResult::kOk) {
      return fail(out, MotionResult::kInvalidInput, message);
    }
    if (profile.duration() > c.t_s * (1.0 + 1e-9) + 1e-9) {
      // The arm cannot be there in time (the pose is isolated on a 5-joint arm: T is fixed).
      fastest_shortfall = std::min(fastest_shortfall, profile.duration() - c.t_s);
      continue;
    }
    internal::TranscriptionProblem problem;
    problem.limits = &limits_;
    problem.fractions = internal::profile_fractions(profile, options_.segments);
    problem.limit_margin = options_.limit_margin;
    problem.q0 = input.q0;
    problem.v0 = v0;
    problem.fix_final_q = false;
    problem.fix_final_v = options_.arrival == ArrivalVelocity::kRest;
    problem.vf = JointVector::Zero(n);
    problem.terminal = &terminal;
    problem.T_max = input.horizon_s;
    problem.smoothing_weight = options_.smoothing_weight;
    internal::warm_start(profile, &problem);
    internal::TranscriptionSolution solution = solver_->solve(problem);
    ++unsolved;  // until verified below
    if (!solution.converged) continue;
    // Judge the trajectory that will be executed (rebuilt from the accelerations), not the knots.
    const JointTrajectory& trajectory = solution.trajectory;
    JointVector q_end(n), v_end(n);
    trajectory.sample(trajectory.duration(), q_end.data(), v_end.data(), nullptr);
    const TipPose<double> tcp = chain_.tip_pose(q_end.data());
    Jacobian J;
    chain_.jacobian(q_end.data(), &J);
    const Eigen::Vector3d v_tcp = J.topRows<3>() * v_end;
    const double velocity_error =
        match_velocity ? (v_tcp - input.vehicle.v_mps).norm() : v_tcp.norm();
    const Eigen::Vector3d p_dock = input.vehicle.p0_m + input.vehicle.v_mps * solution.T;
    const double position_error = (tcp.p_RT - p_dock).norm();
    const double angle_error = rotation_angle(input.vehicle.R_DG, tcp.R_RT);
    const LimitCheck check = check_limits(limits_, trajectory);
    if (position_error > options_.position_tolerance_m ||
        angle_error > options_.orientation_tolerance_rad || !check.ok ||
        (match_velocity && velocity_error > options_.velocity_tolerance_mps)) {
      continue;
    }
    --unsolved;
    out->result = MotionResult::kOk;
    out->T_s = solution.T;
    out->trajectory = std::move(solution.trajectory);
    out->q_dock = q_end;
    out->p_dock_m = p_dock;
    out->position_error_m = position_error;
    out->orientation_error_rad = angle_error;
    out->velocity_error_mps = velocity_error;
    out->limits = check;
    out->solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return MotionResult::kOk;
  }
  out->solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::string text;
  if (candidates.empty()) {
    text = fmt::format(
                  "no interception within the horizon of {:g} s: the vehicle's path has no docking "
                  "pose within the joint limits before t = {:g} s", input.horizon_s, input.horizon_s);
  } else if (unsolved == 0) {
    text = fmt::format(
                  "no interception within the horizon of {:g} s: {} docking pose(s) on the path, "
                  "the arm reaches none in time (closest miss {:.3f} s)", input.horizon_s,
                  out->candidates, fastest_shortfall);
  } else {
    text = fmt::format(
                  "no interception within the horizon of {:g} s: Ipopt found no verified trajectory "
                  "to {} of the {} docking pose(s) on the path that the arm could reach in time{}",
                  input.horizon_s, unsolved, out->candidates,
                  match_velocity ? " with the TCP moving at the vehicle's velocity (which can "
                                   "need joint speeds beyond the limits, e.g. near a singular "
                                   "pose)"
                                 : "");
    return fail(out, MotionResult::kSolverFailed, text);
  }
  return fail(out, MotionResult::kNoInterception, text);
}

}  // namespace dockplan::solver
