#include "dockplan/solver/motion/preparation_motion.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include "dockplan/solver/kinematics/model_error.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "motion/joint_transcription.hpp"

namespace dockplan::solver {
namespace {

// Every checked pair's signed distance at a knot, bounded below per pair.
class ClearanceRows final : public internal::KnotConstraint {
 public:
  ClearanceRows(const ClearanceModel& model, std::vector<double> lower)
      : model_(model), lower_(std::move(lower)) {}

  int rows() const override { return static_cast<int>(lower_.size()); }
  void bounds(double* lower, double* upper) const override {
    std::copy(lower_.begin(), lower_.end(), lower);
    std::fill(upper, upper + rows(), 2e19);
  }
  void evaluate(const double* q, double* g) const override {
    model_.pair_distances(q, &distances_);
    for (int r = 0; r < rows(); ++r) g[r] = distances_[static_cast<std::size_t>(r)].distance_m;
  }
  void jacobian(const double* q, double* dq) const override {
    model_.pair_distances(q, &distances_);
    const int n = model_.dof();
    for (int r = 0; r < rows(); ++r) {
      model_.distance_gradient(q, distances_[static_cast<std::size_t>(r)], dq + r * n);
    }
  }
  std::vector<double>& lower() { return lower_; }

 private:
  const ClearanceModel& model_;
  std::vector<double> lower_;
  mutable std::vector<PairDistance> distances_;
};

// Per pair: the smallest distance over samples_per_segment points inside every segment and the
// knots, and the overall minimum.
std::vector<double> dense_distances(const ClearanceModel& model, const JointTrajectory& trajectory,
                                    int samples_per_segment) {
  std::vector<double> least(model.pairs().size(), std::numeric_limits<double>::infinity());
  std::vector<PairDistance> d;
  JointVector q(trajectory.dof());
  const Eigen::VectorXd& knots = trajectory.knots();
  const auto visit = [&](double t) {
    trajectory.sample(t, q.data(), nullptr, nullptr);
    model.pair_distances(q.data(), &d);
    for (std::size_t r = 0; r < d.size(); ++r) least[r] = std::min(least[r], d[r].distance_m);
  };
  for (int k = 0; k < trajectory.segments(); ++k) {
    for (int s = 0; s < samples_per_segment; ++s) {
      visit(knots[k] + (knots[k + 1] - knots[k]) * s / samples_per_segment);
    }
  }
  visit(trajectory.duration());
  return least;
}

double minimum(const std::vector<double>& v) {
  return v.empty() ? std::numeric_limits<double>::infinity() : *std::min_element(v.begin(), v.end());
}

// The legs home → waypoints → nominal, each the synchronized profile rest to rest, as one
// trajectory.
bool predefined_trajectory(const MotionLimits& limits, const std::vector<JointVector>& via,
                           JointTrajectory* out, std::string* message) {
  std::vector<double> knots{0.0};
  std::vector<JointVector> accelerations;
  for (std::size_t leg = 0; leg + 1 < via.size(); ++leg) {
    SynchronizedProfile profile;
    if (synchronized_profile(limits, {via[leg], {}, via[leg + 1], {}}, &profile, message) !=
        MotionResult::kOk) {
      return false;
    }
    const JointTrajectory part = JointTrajectory::FromProfile(profile);
    const double offset = knots.back();
    for (int k = 0; k < part.segments(); ++k) {
      knots.push_back(offset + part.knots()[k + 1]);
      accelerations.push_back(part.accelerations().col(k));
    }
  }
  Eigen::MatrixXd a(limits.dof(), static_cast<Eigen::Index>(accelerations.size()));
  for (std::size_t k = 0; k < accelerations.size(); ++k) {
    a.col(static_cast<Eigen::Index>(k)) = accelerations[k];
  }
  *out = JointTrajectory(Eigen::Map<Eigen::VectorXd>(knots.data(),
                                                     static_cast<Eigen::Index>(knots.size())),
                         via.front(), JointVector::Zero(limits.dof()), std::move(a));
  return true;
}

}  // namespace

PreparationPlanner::PreparationPlanner(const KinematicChain& chain, const ClearanceModel& clearance,
                                       const PreparationOptions& options)
    : chain_(chain),
      clearance_(clearance),
      limits_(MotionLimits::FromChain(chain)),
      options_(options),
      solver_(std::make_unique<internal::TranscriptionSolver>(internal::TranscriptionSolver::Settings{
          .tolerance = options.tolerance,
          .constraint_tolerance = 1e-9,
          .max_iterations = options.max_iterations,
          .exact_hessian = true})) {
  if (clearance.dof() != chain.dof()) {
    throw std::invalid_argument("clearance model and chain have different joint counts");
  }
  if (options.segments < 1) throw std::invalid_argument("segments must be >= 1");
  for (std::size_t w = 0; w < options.predefined_waypoints.size(); ++w) {
    std::string message;
    if (validate_state(limits_, options.predefined_waypoints[w],
                       "predefined_waypoints[" + std::to_string(w) + "]", 'q',
                       &message) != MotionResult::kOk) {
      throw std::invalid_argument(message);
    }
  }
}

PreparationPlanner::~PreparationPlanner() = default;

MotionResult PreparationPlanner::plan(const JointVector& q_home, const JointVector& q_nominal,
                                      PreparationOutput* out) {
  const auto start = std::chrono::steady_clock::now();
  const auto finish = [&](MotionResult result, std::string message) {
    out->result = result;
    out->message = std::move(message);
    out->solve_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  *out = PreparationOutput{};
  std::string message;
  const MotionInput input{q_home, {}, q_nominal, {}};
  if (validate_state(limits_, q_home, "q_home", 'q', &message) != MotionResult::kOk ||
      validate_state(limits_, q_nominal, "q_nominal", 'q', &message) != MotionResult::kOk) {
    return finish(MotionResult::kInvalidInput, message);
  }
  // Pairs already closer than the clearance at either end may stay that close (a stowed arm
  // rests against the DS by design); every other pair keeps the clearance.
  std::vector<PairDistance> at_home, at_nominal;
  clearance_.pair_distances(q_home.data(), &at_home);
  clearance_.pair_distances(q_nominal.data(), &at_nominal);
  std::vector<double> required(at_home.size());
  for (std::size_t r = 0; r < required.size(); ++r) {
    required[r] = std::min({options_.clearance_m, at_home[r].distance_m - 1e-4,
                            at_nominal[r].distance_m - 1e-4});
  }
  SynchronizedProfile profile;
  if (synchronized_profile(limits_, input, &profile, &message) != MotionResult::kOk) {
    return finish(MotionResult::kInvalidInput, message);
  }
  if (profile.duration() == 0.0) {
    out->trajectory = JointTrajectory(Eigen::VectorXd::Zero(1), q_home,
                                      JointVector::Zero(chain_.dof()), Eigen::MatrixXd(chain_.dof(), 0));
    out->min_clearance_m = minimum(dense_distances(clearance_, out->trajectory, 1));
    out->limits = check_limits(limits_, out->trajectory);
    return finish(MotionResult::kOk, "");
  }

  ClearanceRows rows(clearance_, required);
  internal::TranscriptionProblem problem;
  problem.limits = &limits_;
  problem.fractions = internal::profile_fractions(profile, options_.segments);
  problem.limit_margin = options_.limit_margin;
  problem.q0 = q_home;
  problem.v0 = JointVector::Zero(chain_.dof());
  problem.qf = q_nominal;
  problem.vf = JointVector::Zero(chain_.dof());
  problem.knot = &rows;
  internal::warm_start(profile, &problem);
  std::string why = "Ipopt found no clear motion";
  for (int attempt = 0; attempt < options_.attempts; ++attempt) {
    ++out->attempts;
    internal::TranscriptionSolution solution = solver_->solve(problem);
    if (!solution.converged) {
      why = fmt::format("Ipopt found no clear motion (status {} after {} iterations)",
                   solution.ipopt_status, solution.iterations);
      break;
    }
    const std::vector<double> least =
        dense_distances(clearance_, solution.trajectory, options_.samples_per_segment);
    bool clear = true;
    for (std::size_t r = 0; r < least.size(); ++r) {
      if (least[r] >= required[r] - 1e-6) continue;
      clear = false;
      rows.lower()[r] += required[r] - least[r] + 0.002;  // tighten this pair at the knots
    }
    const LimitCheck check = check_limits(limits_, solution.trajectory);
    if (clear && check.ok) {
      out->duration_s = solution.T;
      out->trajectory = std::move(solution.trajectory);
      out->min_clearance_m = minimum(least);
      out->limits = check;
      return finish(MotionResult::kOk, "");
    }
    why = clear ? "the solution leaves a limit: " + check.violation
                : "a pair stays too close between knots after tightening";
    // Warm-start the next attempt from this solution.
    problem.T_start = solution.T;
    const JointTrajectory& t = solution.trajectory;
    problem.fractions = (t.knots().tail(t.segments()) - t.knots().head(t.segments())) / solution.T;
    problem.q_start = t.knot_positions();
    problem.v_start = t.knot_velocities();
  }

  if (options_.predefined_waypoints.empty()) {
    return finish(MotionResult::kNoClearMotion, why + "; no predefined trajectory configured");
  }
  std::vector<JointVector> via{q_home};
  via.insert(via.end(), options_.predefined_waypoints.begin(), options_.predefined_waypoints.end());
  via.push_back(q_nominal);
  JointTrajectory fallback;
  if (!predefined_trajectory(limits_, via, &fallback, &message)) {
    return finish(MotionResult::kNoClearMotion, why + "; predefined trajectory: " + message);
  }
  const std::vector<double> least =
      dense_distances(clearance_, fallback, options_.samples_per_segment * 4);
  for (std::size_t r = 0; r < least.size(); ++r) {
    if (least[r] >= required[r] - 1e-6) continue;
    const CheckedPair& pair = clearance_.pairs()[r];
    return finish(MotionResult::kNoClearMotion,
                  why + fmt::format("; the predefined trajectory brings {} and {} to {:.4f} m (< {:.4f} m)",
                               pair.link_a.c_str(), pair.link_b.c_str(), least[r], required[r]));
  }
  out->predefined = true;
  out->duration_s = fallback.duration();
  out->min_clearance_m = minimum(least);
  out->limits = check_limits(limits_, fallback);
  out->trajectory = std::move(fallback);
  return finish(MotionResult::kOk, why + "; using the predefined trajectory");
}

std::filesystem::path default_preparation_file(const std::filesystem::path& urdf) {
  return urdf.parent_path() / (urdf.stem().string() + ".preparation.yaml");
}

std::vector<JointVector> read_predefined_waypoints(const std::filesystem::path& path,
                                                   const KinematicChain& chain) {
  const auto bad = [&path](const std::string& what) {
    return ModelError(path.string() + ": " + what);
  };
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw bad(std::string("cannot read YAML: ") + e.what());
  }
  const YAML::Node rows = root["preparation"] ? root["preparation"]["waypoints_deg"] : YAML::Node();
  if (!rows || !rows.IsSequence()) throw bad("preparation.waypoints_deg: missing or not a list");
  const MotionLimits limits = MotionLimits::FromChain(chain);
  std::vector<JointVector> waypoints;
  for (std::size_t w = 0; w < rows.size(); ++w) {
    const std::string field = "preparation.waypoints_deg[" + std::to_string(w) + "]";
    if (!rows[w].IsSequence() || static_cast<int>(rows[w].size()) != chain.dof()) {
      throw bad(field + ": needs " + std::to_string(chain.dof()) + " joint values");
    }
    JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      double value = 0.0;
      try {
        value = rows[w][static_cast<std::size_t>(i)].as<double>();
      } catch (const YAML::Exception&) {
        throw bad(field + "[" + std::to_string(i) + "]: not a number");
      }
      q[i] = chain.joint(i).is_prismatic() ? value : value * std::numbers::pi / 180.0;
    }
    std::string message;
    if (validate_state(limits, q, field, 'q', &message) != MotionResult::kOk) throw bad(message);
    waypoints.push_back(q);
  }
  return waypoints;
}

}  // namespace dockplan::solver
