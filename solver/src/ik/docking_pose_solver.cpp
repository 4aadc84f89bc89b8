#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ik/chain_structure.hpp"
#include "ik/docking_pose_constrained.hpp"
#include "ik/docking_pose_fast.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/joint_distance.hpp"
#include "dockplan/solver/kinematics/reach.hpp"

namespace dockplan::solver {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

[[noreturn]] void reject(const std::string& field, const std::string& value, const std::string& why) {
  throw std::invalid_argument(field + " = " + value + ": " + why);
}

// Radical inverse in base b: the k-th Halton coordinate, deterministic and well spread.
double halton(int k, int base) {
  double f = 1.0, r = 0.0;
  for (int i = k; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

std::pair<double, double> seed_range(const Joint& j) {
  if (j.type == JointType::kContinuous) return {-std::numbers::pi, std::numbers::pi};
  return {j.limits.lower, j.limits.upper};
}

// Distance from point p to the line through o along the unit vector d.
double point_line_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d r = p - o;
  return (r - d * d.dot(r)).norm();
}

}  // namespace

std::string_view to_string(NoPoseReason reason) {
  switch (reason) {
    case NoPoseReason::kNone: return "none";
    case NoPoseReason::kOutOfReach: return "out of reach";
    case NoPoseReason::kJointLimits: return "joint limits";
    case NoPoseReason::kCollision: return "collision";
    case NoPoseReason::kNotFound: return "not found";
    case NoPoseReason::kSolverError: return "solver error";
    case NoPoseReason::kOutOfPlane: return "out of plane";
  }
  return "unknown";
}

DockingPoseSolver::DockingPoseSolver(const KinematicChain& chain, const ClearanceModel* clearance,
                                     const DockingPoseOptions& options)
    : chain_(chain), clearance_(clearance), options_(options) {
  const int n = chain.dof();
  if (!std::isfinite(options.clearance_m) || options.clearance_m < 0.0) {
    reject("clearance_m", std::to_string(options.clearance_m), "must be finite and >= 0 (m)");
  }
  if (!(options.tolerance > 0.0)) reject("tolerance", std::to_string(options.tolerance), "must be > 0");
  if (options.seeds < 0) reject("seeds", std::to_string(options.seeds), "must be >= 0");
  if (options.max_iterations < 1) {
    reject("max_iterations", std::to_string(options.max_iterations), "must be >= 1");
  }
  if (!std::isfinite(options.roll_rad)) reject("roll_rad", std::to_string(options.roll_rad), "must be finite");
  if (!options.joint_weights.empty() && static_cast<int>(options.joint_weights.size()) != n) {
    reject("joint_weights", std::to_string(options.joint_weights.size()) + " entries",
           "the chain has " + std::to_string(n) + " joints");
  }
  if (!options.reference.empty() && static_cast<int>(options.reference.size()) != n) {
    reject("reference", std::to_string(options.reference.size()) + " entries",
           "the chain has " + std::to_string(n) + " joints");
  }
  if (clearance != nullptr && clearance->dof() != n) {
    reject("clearance", std::to_string(clearance->dof()) + " joints", "the chain has " + std::to_string(n));
  }
  weights_ = JointVector(n);
  for (int i = 0; i < n; ++i) {
    weights_[i] = options.joint_weights.empty() ? 1.0 / chain.joint(i).limits.velocity
                                                : options.joint_weights[i];
  }
  static constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  for (int k = 0; k < options.seeds; ++k) {
    JointVector q(n);
    for (int i = 0; i < n; ++i) {
      const auto [lo, hi] = seed_range(chain.joint(i));
      q[i] = lo + (hi - lo) * halton(k + 1, kPrimes[i]);
    }
    seeds_.push_back(q);
  }
  reach_bound_m_ = reach_upper_bound(chain);
  {
    // Judged at configurations of their own, so that it holds with any number of seeds.
    std::vector<JointVector> samples;
    for (int k = 0; k < 6; ++k) {
      JointVector q(n);
      for (int i = 0; i < n; ++i) {
        const auto [lo, hi] = seed_range(chain.joint(i));
        q[i] = lo + (hi - lo) * halton(k + 101, kPrimes[i]);
      }
      samples.push_back(q);
    }
    auto structure = std::make_shared<internal::ChainStructure>(internal::ChainStructure::Of(chain, options.mode, samples));
    // Seeds that differ only in a free joint converge to poses that differ only there: hold it.
    for (const int i : structure->free_joints) {
      const Joint& j = chain.joint(i);
      const double fixed = !options.reference.empty() ? options.reference[static_cast<std::size_t>(i)]
                           : j.type == JointType::kContinuous ? 0.0
                                                              : 0.5 * (j.limits.lower + j.limits.upper);
      for (JointVector& q : seeds_) q[i] = fixed;
    }
    structure_ = std::move(structure);
  }
}

double DockingPoseSolver::plane_distance(const ApproachPath& path) const {
  return structure_ ? structure_->plane_distance(path) : std::numeric_limits<double>::quiet_NaN();
}

bool DockingPoseSolver::docks_in_plane_only() const { return structure_ && structure_->planar; }

int DockingPoseSolver::turning_joint() const { return structure_ ? structure_->turning_joint : -1; }

const std::vector<int>& DockingPoseSolver::free_joints() const {
  static const std::vector<int> kNone;
  return structure_ ? structure_->free_joints : kNone;
}

void DockingPoseSolver::check_seed(const JointVector& seed, const char* what) const {
  if (seed.size() != chain_.dof()) {
    reject(what, std::to_string(seed.size()) + " entries", "the chain has " +
           std::to_string(chain_.dof()) + " joints");
  }
  if (!seed.allFinite()) reject(what, "non-finite values", "every entry must be finite (rad, m)");
}

JointVector DockingPoseSolver::reference_for(const JointVector& seed) const {
  if (options_.reference.empty()) return seed;
  return Eigen::Map<const Eigen::VectorXd>(options_.reference.data(), chain_.dof());
}

NoPoseReason DockingPoseSolver::reach_check(const ApproachPath& path) const {
  // Every tip position lies within reach_bound_m_ of the first joint's origin, so a path line
  // farther from it has no docking pose. reach() is a sampled lower bound: rejecting against it
  // would turn away paths the arm can grasp.
  const double distance =
      point_line_distance(chain_.joint(0).X_PJ.translation(), path.p_DP(), path.direction().d());
  if (distance > reach_bound_m_ + 1e-9) return NoPoseReason::kOutOfReach;
  // A docking pose has its TCP on the path, in the arm's plane: a path off every plane the arm
  // turns to has residual at least its distance from the nearest.
  if (docks_in_plane_only() && plane_distance(path) > options_.tolerance) return NoPoseReason::kOutOfPlane;
  return NoPoseReason::kNone;
}

void DockingPoseSolver::wrap_into_limits(JointVector* q) const {
  for (int i = 0; i < chain_.dof(); ++i) {
    const Joint& j = chain_.joint(i);
    double& v = (*q)[i];
    if (j.is_prismatic()) continue;
    if (j.type == JointType::kContinuous) {
      v = wrapped_angle(v);
      continue;
    }
    if (v > j.limits.upper) v -= kTwoPi * std::ceil((v - j.limits.upper) / kTwoPi);
    if (v < j.limits.lower) v += kTwoPi * std::ceil((j.limits.lower - v) / kTwoPi);
    if (v > j.limits.upper) v -= kTwoPi;  // no turn fits: keep the value nearest the range
  }
}

bool DockingPoseSolver::same_pose(const JointVector& a, const JointVector& b) const {
  return joint_distance(chain_, a, b) < options_.duplicate_tolerance_rad;
}

bool DockingPoseSolver::verify(const ApproachPath& path, const JointVector& q,
                               DockingPose* pose) const {
  check_seed(q, "q");
  const internal::DockingTarget target = internal::DockingTarget::Of(path, options_);
  DockingPose result;
  result.q = q;
  result.residual = internal::docking_error(chain_, target, q.data(), &result.s_m);
  result.clearance_m = std::numeric_limits<double>::infinity();
  const bool within = chain_.within_limits(q);
  const bool docked = within && result.residual <= options_.tolerance;
  bool clear = true;
  if (clearance_ != nullptr && docked) {
    if (options_.report_clearance) {
      result.clearance_m = clearance_->min_clearance(q.data());
      clear = result.clearance_m >= options_.clearance_m;
    } else {
      clear = clearance_->is_clear(q.data(), options_.clearance_m);
      result.clearance_m = options_.clearance_m;
    }
  }
  if (pose != nullptr) *pose = result;
  return docked && clear;
}

std::optional<DockingPose> DockingPoseSolver::accept(const ApproachPath& path, JointVector q,
                                                     NoPoseReason* why) const {
  wrap_into_limits(&q);
  DockingPose pose;
  if (verify(path, q, &pose)) return pose;
  if (why != nullptr && pose.residual <= options_.tolerance) {
    *why = chain_.within_limits(q) ? NoPoseReason::kCollision : NoPoseReason::kJointLimits;
  }
  return std::nullopt;
}

std::optional<DockingPose> DockingPoseSolver::solve_fast(const ApproachPath& path,
                                                         const JointVector& seed) const {
  check_seed(seed, "seed");
  const internal::DockingTarget target = target_for(path);
  const JointVector start = seed_for(path, target, seed);
  const internal::FastSolve fast =
      internal::solve_docking_lm(chain_, target, start, reference_for(start), weights_, options_);
  if (!fast.converged) return std::nullopt;
  return accept(path, fast.q, nullptr);
}

std::optional<DockingPose> DockingPoseSolver::solve_constrained(const ApproachPath& path,
                                                                const JointVector& seed) const {
  return constrained(path, seed, nullptr);
}

std::optional<DockingPose> DockingPoseSolver::constrained(const ApproachPath& path, const JointVector& seed,
                                                          bool* ipopt_error) const {
  check_seed(seed, "seed");
  const internal::DockingTarget target = target_for(path);
  const JointVector start = seed_for(path, target, seed);
  const JointVector reference = reference_for(start);
  const internal::ConstrainedSolve solved =
      internal::solve_docking_ipopt(chain_, clearance_, target, start, reference, weights_, options_);
  if (ipopt_error != nullptr && solved.outcome == internal::IpoptOutcome::kError) *ipopt_error = true;
  if (!solved.solved) return std::nullopt;
  if (auto pose = accept(path, solved.q, nullptr)) return pose;
  // Ipopt stops at its own tolerance; a few LM steps from there reach ours without leaving the
  // pose Ipopt chose (for a redundant arm the walk keeps the same reference).
  const internal::FastSolve polished =
      internal::solve_docking_lm(chain_, target, solved.q, reference, weights_, options_);
  if (!polished.converged) return std::nullopt;
  return accept(path, polished.q, nullptr);
}

std::optional<DockingPose> DockingPoseSolver::solve_one(const ApproachPath& path,
                                                        const JointVector& seed) const {
  if (auto pose = solve_fast(path, seed)) return pose;
  if (reach_check(path) != NoPoseReason::kNone) return std::nullopt;
  for (const JointVector& s : seeds_) {
    if (auto pose = solve_fast(path, s)) return pose;
  }
  if (auto pose = solve_constrained(path, seed)) return pose;
  const int attempts = std::min<int>(options_.constrained_attempts, static_cast<int>(seeds_.size()));
  for (int k = 0; k < attempts; ++k) {
    if (auto pose = solve_constrained(path, seeds_[k])) return pose;
  }
  return std::nullopt;
}

internal::DockingTarget DockingPoseSolver::target_for(const ApproachPath& path) const {
  internal::DockingTarget target = internal::DockingTarget::Of(path, options_);
  // On a planar arm the turning joint alone decides whether the arm's plane holds the path; the
  // rows that say so are dependent at every docking pose, so LM from a seed turned elsewhere
  // converges slowly or not at all, and the KKT walk and Ipopt, which need independent rows,
  // stall. Turned exactly and held, only the in-plane problem is left.
  if (!docks_in_plane_only() || !(plane_distance(path) <= options_.tolerance)) return target;
  const std::optional<Eigen::Vector3d> normal = structure_->path_plane_normal(path);
  if (!normal) return target;
  target.held_joint = structure_->turning_joint;
  target.plane_normal = *normal;
  target.idle_joints = 1 + static_cast<int>(structure_->free_joints.size());
  return target;
}

JointVector DockingPoseSolver::seed_for(const ApproachPath& path, const internal::DockingTarget& target,
                                        const JointVector& seed) const {
  JointVector start = seed;
  if (target.held_joint >= 0) structure_->align(chain_, path, &start);
  return start;
}

void DockingPoseSolver::add_distinct(std::vector<DockingPose>* poses, DockingPose pose) const {
  for (const DockingPose& p : *poses) {
    if (same_pose(p.q, pose.q)) return;
  }
  poses->push_back(std::move(pose));
}

std::vector<DockingPose> DockingPoseSolver::solve_from(const ApproachPath& path,
                                                       std::span<const JointVector> seeds) const {
  std::vector<DockingPose> poses;
  for (const JointVector& seed : seeds) {
    if (auto pose = solve_fast(path, seed)) add_distinct(&poses, std::move(*pose));
  }
  return poses;
}

PathPoses DockingPoseSolver::solve_all(const ApproachPath& path,
                                       std::span<const JointVector> warm_starts) const {
  PathPoses out;
  if (const NoPoseReason geometry = reach_check(path); geometry != NoPoseReason::kNone) {
    out.reason = geometry;
    return out;
  }
  const internal::DockingTarget target = target_for(path);
  NoPoseReason why = NoPoseReason::kNotFound;
  std::vector<JointVector> retry;  // seeds whose LM solution broke a limit or the clearance
  const auto try_seed = [&](const JointVector& seed) {
    check_seed(seed, "warm start");
    const JointVector start = seed_for(path, target, seed);
    const internal::FastSolve fast =
        internal::solve_docking_lm(chain_, target, start, reference_for(start), weights_, options_);
    if (!fast.converged) return;
    NoPoseReason seed_why = NoPoseReason::kNotFound;
    if (auto pose = accept(path, fast.q, &seed_why)) {
      add_distinct(&out.poses, std::move(*pose));
    } else {
      if (why == NoPoseReason::kNotFound || seed_why == NoPoseReason::kCollision) why = seed_why;
      // A held planar arm's LM pose lies on its pose family, often only past a limit (the rail
      // and s slide the grasp point together, and LM stops wherever it meets the family): Ipopt
      // from there only has to slide back along it.
      retry.push_back(target.held_joint >= 0 ? JointVector(fast.q) : seed);
    }
  };
  for (const JointVector& seed : warm_starts) try_seed(seed);
  for (const JointVector& seed : seeds_) try_seed(seed);

  // Ipopt can find what the unconstrained LM cannot: where the solution set is a continuum
  // (redundant arm, axis mode), the bounds and the clearance constraints move the pose along it to
  // a valid one. Isolated poses outside the limits stay outside: no Ipopt for those, unless the
  // clearance is what rejected them.
  const bool redundant = internal::constraint_rows(options_.mode) < chain_.dof() + 1;
  const bool worth_it = redundant || why == NoPoseReason::kCollision;
  const int attempts =
      worth_it ? std::min<int>(options_.constrained_attempts, static_cast<int>(retry.size())) : 0;
  bool ipopt_error = false;
  out.constrained_solves = attempts;
  for (int k = 0; k < attempts; ++k) {
    if (auto pose = constrained(path, retry[k], &ipopt_error)) add_distinct(&out.poses, std::move(*pose));
  }
  if (out.poses.empty()) out.reason = ipopt_error ? NoPoseReason::kSolverError : why;
  return out;
}

}  // namespace dockplan::solver
