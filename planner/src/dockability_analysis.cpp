#include "dockplan/planner/dockability_analysis.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "dockplan/planner/approach_region.hpp"
#include "dockplan/planner/dockability_metric.hpp"
#include "dockplan/planner/optimal_approach_path.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/joint_distance.hpp"
#include "dockplan/solver/kinematics/reach.hpp"
#include "parallel_for.hpp"

namespace dockplan::planner {
namespace {

using solver::DockingPose;
using solver::JointVector;

constexpr double kDegree = std::numbers::pi / 180.0;
// A neighbour's pose this close (solver::joint_distance) to a pose a path already has is on
// that branch: seeding from it again would only find the same pose.
constexpr double kSameBranchRad = 0.15;
// A redundant arm's docking poses of one path form continuous families (its self-motion), so
// "every pose" is no finite set: each path keeps a bounded representative set instead (at most
// kRepresentatives poses, pairwise at least kRepresentativeSpacingRad apart), the first found in
// the search's fixed order. Every representative is a verified docking pose, so the metric over
// them is a lower bound of the metric over the families (docs/design.md "Redundant arms").
constexpr int kRepresentatives = 6;
constexpr double kRepresentativeSpacingRad = 0.5;
// Ipopt runs a redundant arm's seeding path gets, and only when no LM seed gave a pose there: where
// LM found one, Ipopt adds only more points of the same families.
constexpr int kRedundantConstrainedAttempts = 2;

// Poses found so far for one path, each stamped with when it was found, and when the path last
// took seeds from its neighbours (stamps count up over one direction's continuation).
struct PathState {
  std::vector<DockingPose> poses;
  std::vector<long> stamp;
  long looked = -1;
};

struct DirectionWork {
  solver::ApproachDirection direction{0.0, 0.0};
  std::vector<char> in_reach;  // path within the chain's reach sphere
  std::vector<PathState> paths;
};

// Acceleration limits are needed only by the acceleration-aware metric.
const solver::KinematicChain& checked(const solver::KinematicChain& chain, const Study& study) {
  if (study.acceleration_aware) chain.require_acceleration_limits("the study's acceleration_aware metric");
  return chain;
}

class Analyzer {
 public:
  Analyzer(const solver::KinematicChain& chain, const solver::ClearanceModel* clearance,
           const Study& study, const AnalysisOptions& options)
      : chain_(checked(chain, study)),
        study_(study),
        options_(options),
        redundant_(chain.dof() + 1 > (study.mode == solver::OrientationMode::kFull ? 6 : 5)),
        solver_(chain, study.collision_checking ? clearance : nullptr, solver_options(chain, study, options, 0)),
        constrained_solver_(chain, study.collision_checking ? clearance : nullptr,
                            solver_options(chain, study, options, kRedundantConstrainedAttempts)),
        p_DR_(study_reference_point(study, chain)),
        origin_(chain.joint(0).X_PJ.translation()),
        reach_(solver::reach_upper_bound(chain)),
        started_(std::chrono::steady_clock::now()) {
    if (study.collision_checking && clearance == nullptr) {
      throw std::invalid_argument("analyze: the study checks collisions but no ClearanceModel was given");
    }
  }

  Analysis run() {
    const int n = study_.grid.n;
    work_.resize(study_.directions.size());
    for (std::size_t d = 0; d < work_.size(); ++d) prepare(d);

    // Multi-start on a coarse sub-grid of every direction, all shared out at once.
    const int stride = std::max(1, static_cast<int>(std::lround(options_.search.seed_spacing_m / study_.grid.step_m)));
    std::vector<std::pair<int, int>> coarse;
    for (std::size_t d = 0; d < work_.size(); ++d) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const bool on_sub_grid = (i % stride == 0 || i == n - 1) && (j % stride == 0 || j == n - 1);
          if (on_sub_grid && work_[d].in_reach[static_cast<std::size_t>(i * n + j)]) {
            coarse.emplace_back(static_cast<int>(d), i * n + j);
          }
        }
      }
    }
    std::atomic<int> done{0};
    internal::parallel_for(static_cast<int>(coarse.size()), options_.threads, [&](int index) {
      const auto [d, k] = coarse[static_cast<std::size_t>(index)];
      PathState& state = work_[static_cast<std::size_t>(d)].paths[static_cast<std::size_t>(k)];
      for (auto& pose : seed_poses(path(static_cast<std::size_t>(d), k))) add(state, pose, 0);
      const int finished = ++done;
      if (finished % std::max(1, static_cast<int>(coarse.size()) / 10) == 0) {
        report("multi-start seeds: " + std::to_string(finished) + "/" + std::to_string(coarse.size()) + " paths");
      }
    });

    Analysis analysis;
    analysis.model_name = chain_.model_name();
    for (const auto& joint : chain_.joints()) analysis.joint_names.push_back(joint.name);
    analysis.study = study_;
    analysis.search = options_.search;
    analysis.directions.resize(work_.size());
    std::atomic<int> directions_done{0};
    internal::parallel_for(static_cast<int>(work_.size()), options_.threads, [&](int d) {
      const std::string solves = continue_over_grid(static_cast<std::size_t>(d));
      DirectionAnalysis& out = analysis.directions[static_cast<std::size_t>(d)];
      collect(static_cast<std::size_t>(d), &out);
      evaluate_direction(study_, chain_, &out);
      work_[static_cast<std::size_t>(d)].paths = {};  // free the working copy
      std::string line;
      line = fmt::format(
                    "direction {}/{} (heading {:g} deg, pitch {:g} deg): {} feasible, {} guaranteed paths; "
                    "continuation solves per sweep {}",
                    ++directions_done, work_.size(), out.direction.heading_deg, out.direction.pitch_deg,
                    out.feasible.count, out.guaranteed.count, solves.c_str());
      if (solver_.docks_in_plane_only()) line += in_plane_note(static_cast<std::size_t>(d));
      report(line);
    });
    return analysis;
  }

 private:
  // constrained_attempts applies to redundant arms only (see kRedundantConstrainedAttempts).
  static solver::DockingPoseOptions solver_options(const solver::KinematicChain& chain, const Study& study,
                                                   const AnalysisOptions& analysis, int constrained_attempts) {
    solver::DockingPoseOptions options;
    options.seeds = analysis.search.multistart_seeds;
    options.mode = study.mode;
    options.roll_rad = study.vehicle_roll_rad;
    options.clearance_m = study.clearance_m;
    // With as many equations as unknowns (q and s) the docking poses are isolated points, which
    // the multi-start LM finds; a constrained re-solve of a pose outside the limits or in
    // collision cannot move it. Ipopt only pays where the solution set is a continuum.
    const int equations = study.mode == solver::OrientationMode::kFull ? 6 : 5;
    options.constrained_attempts = chain.dof() + 1 <= equations ? 0 : constrained_attempts;
    return options;
  }

  // Multi-start poses of one seeding path; a redundant arm's path gets Ipopt only when LM found none.
  std::vector<DockingPose> seed_poses(const solver::ApproachPath& p) const {
    std::vector<DockingPose> poses = solver_.solve_all(p).poses;
    if (redundant_ && poses.empty()) poses = constrained_solver_.solve_all(p).poses;
    return poses;
  }

  void prepare(std::size_t d) {
    const int n = study_.grid.n;
    DirectionWork& w = work_[d];
    const StudyDirection& sd = study_.directions[d];
    w.direction = solver::ApproachDirection(sd.heading_deg * kDegree, sd.pitch_deg * kDegree);
    w.in_reach.assign(static_cast<std::size_t>(n * n), 0);
    w.paths.assign(static_cast<std::size_t>(n * n), {});
    for (int k = 0; k < n * n; ++k) {
      const Eigen::Vector3d r = origin_ - path(d, k).p_DP();
      const double off_line = (r - r.dot(w.direction.d()) * w.direction.d()).norm();
      // reach_check() also turns away the paths a planar arm cannot dock in axis mode.
      w.in_reach[static_cast<std::size_t>(k)] =
          off_line <= reach_ + 1e-9 && solver_.reach_check(path(d, k)) == solver::NoPoseReason::kNone;
    }
  }

  solver::ApproachPath path(std::size_t d, int k) const {
    const int n = study_.grid.n;
    return solver::ApproachPath(work_[d].direction, study_.grid.offset(k / n), study_.grid.offset(k % n), p_DR_);
  }

  // What limits a planar arm, said where the user sees the feasible count.
  std::string in_plane_note(std::size_t d) const {
    const int n = study_.grid.n;
    int in_plane = 0;
    for (int k = 0; k < n * n; ++k) in_plane += solver_.plane_distance(path(d, k)) <= solver_.options().tolerance;
    return fmt::format(
        "; this arm keeps its TCP and gripper axis in one plane that only the {} joint turns: "
        "it docks only paths in such a plane, {} of the {} grid paths",
        chain_.joint(solver_.turning_joint()).name, in_plane, n * n);
  }

  // Adds pose unless the path has it already; true when it was new.
  bool add(PathState& state, const DockingPose& pose, long stamp) const {
    for (const auto& known : state.poses) {
      if (solver_.same_pose(known.q, pose.q)) return false;
    }
    if (redundant_) {
      if (static_cast<int>(state.poses.size()) >= kRepresentatives) return false;
      for (const auto& known : state.poses) {
        if (solver::joint_distance(chain_, known.q, pose.q) < kRepresentativeSpacingRad) return false;
      }
    }
    state.poses.push_back(pose);
    state.stamp.push_back(stamp);
    return true;
  }

  // Seeds every path from its neighbours' poses, sweeping forward and backward in raster order
  // until a sweep finds nothing new.
  std::string continue_over_grid(std::size_t d) {
    const int n = study_.grid.n;
    DirectionWork& w = work_[d];
    std::vector<JointVector> seeds;
    seeds.reserve(64);
    std::string log;
    long clock = 0;  // coarse poses carry stamp 0: every path's first look takes them
    for (int sweep = 0; sweep < options_.search.max_sweeps; ++sweep) {
      bool changed = false;
      long solves = 0;
      for (int step = 0; step < n * n; ++step) {
        const int k = sweep % 2 == 0 ? step : n * n - 1 - step;
        if (!w.in_reach[static_cast<std::size_t>(k)]) continue;
        PathState& state = w.paths[static_cast<std::size_t>(k)];
        gather_seeds(w, k, &seeds);
        state.looked = ++clock;
        if (seeds.empty()) continue;
        solves += static_cast<long>(seeds.size());
        for (const auto& pose : solver_.solve_from(path(d, k), seeds)) changed |= add(state, pose, ++clock);
      }
      if (!log.empty()) log += '+';
      log += std::to_string(solves);
      if (!changed) break;
    }
    return log;
  }

  // Neighbours' poses found since this path last looked that lie on no branch the path already
  // has, one per branch: a seed that failed once is never retried.
  void gather_seeds(const DirectionWork& w, int k, std::vector<JointVector>* seeds) const {
    static constexpr int kOrder[8][2] = {{0, -1}, {-1, 0}, {0, 1}, {1, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    const int n = study_.grid.n;
    const int i = k / n, j = k % n;
    const PathState& own = w.paths[static_cast<std::size_t>(k)];
    seeds->clear();
    // A full representative set takes no more seeds; a redundant arm's seeds nearer than the
    // representative spacing to a pose the path has would only be dropped.
    const int room = redundant_ ? kRepresentatives - static_cast<int>(own.poses.size()) : 1 << 30;
    if (room <= 0) return;
    const double same_branch = redundant_ ? kRepresentativeSpacingRad : kSameBranchRad;
    for (const auto& [di, dj] : kOrder) {
      const int a = i + di, b = j + dj;
      if (a < 0 || b < 0 || a >= n || b >= n) continue;
      const PathState& other = w.paths[static_cast<std::size_t>(a * n + b)];
      for (std::size_t p = 0; p < other.poses.size(); ++p) {
        if (other.stamp[p] <= own.looked) continue;
        const JointVector& q = other.poses[p].q;
        auto near = [&](const JointVector& x) { return solver::joint_distance(chain_, x, q) < same_branch; };
        if (std::any_of(own.poses.begin(), own.poses.end(), [&](const DockingPose& x) { return near(x.q); })) continue;
        if (std::any_of(seeds->begin(), seeds->end(), near)) continue;
        seeds->push_back(q);
        if (static_cast<int>(seeds->size()) >= room) return;
      }
    }
  }

  void collect(std::size_t d, DirectionAnalysis* out) const {
    const int n = study_.grid.n;
    const DirectionWork& w = work_[d];
    out->direction = study_.directions[d];
    out->offsets_m.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) out->offsets_m[static_cast<std::size_t>(k)] = study_.grid.offset(k);
    out->pose_count.assign(static_cast<std::size_t>(n * n), 0);
    out->first_pose.assign(static_cast<std::size_t>(n * n + 1), 0);
    for (int k = 0; k < n * n; ++k) {
      std::vector<DockingPose> poses = w.paths[static_cast<std::size_t>(k)].poses;
      // Canonical order, whichever seed found a pose first.
      std::sort(poses.begin(), poses.end(), [](const DockingPose& a, const DockingPose& b) {
        return std::lexicographical_compare(a.q.data(), a.q.data() + a.q.size(), b.q.data(), b.q.data() + b.q.size());
      });
      out->first_pose[static_cast<std::size_t>(k)] = static_cast<int>(out->poses.size());
      out->pose_count[static_cast<std::size_t>(k)] = static_cast<int>(poses.size());
      for (const auto& pose : poses) {
        out->poses.push_back({k / n, k % n, pose.s_m, pose.q, pose.clearance_m, manipulability(chain_, pose.q)});
      }
    }
    out->first_pose[static_cast<std::size_t>(n * n)] = static_cast<int>(out->poses.size());
  }

  void report(const std::string& line) {
    if (!options_.progress) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    std::string prefix = fmt::format("[{:6.2f} s] ", s);
    const std::lock_guard lock(progress_mutex_);
    options_.progress(prefix + line);
  }

  const solver::KinematicChain& chain_;
  const Study& study_;
  const AnalysisOptions& options_;
  bool redundant_;  // more unknowns (q, s) than docking conditions: poses form families
  solver::DockingPoseSolver solver_;
  solver::DockingPoseSolver constrained_solver_;  // redundant arms' Ipopt fallback at seeding paths
  Eigen::Vector3d p_DR_;
  Eigen::Vector3d origin_;
  double reach_;
  std::chrono::steady_clock::time_point started_;
  std::vector<DirectionWork> work_;
  std::mutex progress_mutex_;
};

std::vector<double> ranks(std::span<const double> x) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> rank(x.size());
  for (std::size_t start = 0; start < order.size();) {
    std::size_t end = start;
    while (end + 1 < order.size() && x[order[end + 1]] == x[order[start]]) ++end;
    const double average = 0.5 * static_cast<double>(start + end) + 1.0;
    for (std::size_t k = start; k <= end; ++k) rank[order[k]] = average;
    start = end + 1;
  }
  return rank;
}

}  // namespace

double manipulability(const solver::KinematicChain& chain, const JointVector& q) {
  solver::Jacobian J(6, chain.dof());
  chain.jacobian(q.data(), &J);
  const double det = chain.dof() < 6 ? (J.transpose() * J).determinant() : (J * J.transpose()).determinant();
  return std::sqrt(std::max(0.0, det));
}

double spearman(std::span<const double> x, std::span<const double> y) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.size() != y.size() || x.size() < 2) return nan;
  const auto rx = ranks(x), ry = ranks(y);
  const double mean = 0.5 * static_cast<double>(x.size() + 1);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (rx[k] - mean) * (ry[k] - mean);
    sxx += (rx[k] - mean) * (rx[k] - mean);
    syy += (ry[k] - mean) * (ry[k] - mean);
  }
  if (sxx == 0.0 || syy == 0.0) return nan;
  return sxy / std::sqrt(sxx * syy);
}

void evaluate_direction(const Study& study, const solver::KinematicChain& chain, DirectionAnalysis* direction) {
  const int n = study.grid.n;
  const auto size = static_cast<std::size_t>(n * n);
  std::vector<JointVector> q;
  q.reserve(direction->poses.size());
  for (const auto& pose : direction->poses) q.push_back(pose.q);
  const TransferTime transfer(chain, study.acceleration_aware);
  const PoseGridView all{n, direction->first_pose, q};

  if (study.branch_policy == BranchPolicy::kBest) {
    MetricResult metric = dockability_metric(all, study.grid.step_m, study.d_th_m, transfer);
    direction->metric_mps = std::move(metric.metric_mps);
    direction->best_pose = std::move(metric.best_pose);
  } else {
    const std::vector<int> chosen = select_continuous_branch(all, mid_range(chain), transfer);
    std::vector<int> first(size + 1, 0);
    std::vector<JointVector> one;
    for (std::size_t k = 0; k < size; ++k) {
      first[k] = static_cast<int>(one.size());
      if (chosen[k] >= 0) one.push_back(q[static_cast<std::size_t>(chosen[k])]);
    }
    first[size] = static_cast<int>(one.size());
    MetricResult metric = dockability_metric({n, first, one}, study.grid.step_m, study.d_th_m, transfer);
    direction->metric_mps = std::move(metric.metric_mps);
    direction->best_pose = chosen;
  }

  std::vector<char> feasible(size), guaranteed(size);
  std::vector<double> manip, metric;
  for (std::size_t k = 0; k < size; ++k) {
    feasible[k] = direction->best_pose[k] >= 0;
    guaranteed[k] = feasible[k] && direction->metric_mps[k] >= study.v_th_mps;
    if (feasible[k]) {
      manip.push_back(direction->poses[static_cast<std::size_t>(direction->best_pose[k])].manipulability);
      metric.push_back(direction->metric_mps[k]);
    }
  }
  direction->feasible = label_regions(feasible, direction->offsets_m);
  direction->guaranteed = label_regions(guaranteed, direction->offsets_m);
  const OptimalPaths optimal = optimal_approach_paths(guaranteed, study.grid);
  direction->mec = optimal.mec;
  direction->inscribed = optimal.inscribed;
  direction->manipulability_spearman = spearman(manip, metric);
}

Analysis analyze(const solver::KinematicChain& chain, const solver::ClearanceModel* clearance,
                 const Study& study, const AnalysisOptions& options) {
  const std::string origin = "study '" + study.name + "'";
  validate_study(study, origin);
  check_study_reach(study, chain, origin);
  Analyzer analyzer(chain, clearance, study, options);
  return analyzer.run();
}

}  // namespace dockplan::planner
