#pragma once
// A small analysis built in memory for the transport tests: two directions on a 5 × 5 grid with a
// known metric field, regions and optimal paths from the planner's own functions, and one pose
// per feasible path (q chosen per path so every path's pose is distinct and checkable by FK).

#include <string>
#include <vector>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/approach_region.hpp"
#include "dockplan/planner/optimal_approach_path.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::testing {

/// A query (designated initialisers would trip -Wmissing-field-initializers).
inline planner::PlanQuery query(double heading_rad, double pitch_rad,
                                std::optional<Eigen::Vector2d> offset_m = std::nullopt,
                                planner::NominalPath nominal = planner::NominalPath::kInscribed) {
  planner::PlanQuery q;
  q.heading_rad = heading_rad;
  q.pitch_rad = pitch_rad;
  q.offset_m = offset_m;
  q.nominal = nominal;
  return q;
}

inline std::string reference_urdf() {
  return std::string(DOCKPLAN_SOURCE_DIR) + "/models/reference_5dof.urdf";
}

inline solver::KinematicChain reference_chain() {
  return solver::KinematicChain::FromUrdfFile(reference_urdf(), {});
}

/// q of the pose of path (i, j): distinct per path, within the reference arm's limits.
inline solver::JointVector pose_q(int dof, int i, int j, int direction) {
  solver::JointVector q = solver::JointVector::Zero(dof);
  for (int k = 0; k < dof; ++k) q[k] = 0.05 * (i - 2) + 0.03 * (j - 2) * (k % 2 ? -1 : 1) + 0.1 * direction;
  return q;
}

/// metric(i, j) of direction 0: a cone peaked at the grid centre (v_th 0.15 keeps the inner 3 × 3
/// plus the 4 edge midpoints); direction 1: every path below v_th (Q empty).
inline double small_metric(int direction, int i, int j) {
  if (direction == 1) return 0.05;
  const int r = std::abs(i - 2) + std::abs(j - 2);
  return 0.40 - 0.10 * r;  // 0.40 centre, 0.30, 0.20, 0.10, 0.00 at the corners
}

inline planner::Analysis small_analysis(const solver::KinematicChain& chain) {
  planner::Analysis analysis;
  analysis.model_name = chain.model_name();
  analysis.model_sha256 = std::string(64, 'a');
  for (const auto& joint : chain.joints()) analysis.joint_names.push_back(joint.name);
  planner::Study& study = analysis.study;
  study.name = "small";
  study.directions = {{180.0, 0.0}, {210.0, 0.0}};
  study.grid = {.extent_m = 0.2, .step_m = 0.1, .n = 5};
  study.d_th_m = 0.15;
  study.v_th_mps = 0.15;
  const int n = study.grid.n;
  for (int d = 0; d < 2; ++d) {
    planner::DirectionAnalysis direction;
    direction.direction = study.directions[d];
    for (int k = 0; k < n; ++k) direction.offsets_m.push_back(study.grid.offset(k));
    std::vector<char> feasible(n * n), in_Q(n * n);
    direction.first_pose.push_back(0);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double m = small_metric(d, i, j);
        const bool has_pose = m > 0.0;
        feasible[i * n + j] = has_pose;
        in_Q[i * n + j] = m >= study.v_th_mps;
        direction.pose_count.push_back(has_pose ? 1 : 0);
        direction.metric_mps.push_back(m);
        direction.best_pose.push_back(has_pose ? static_cast<int>(direction.poses.size()) : -1);
        if (has_pose) {
          planner::AnalyzedPose pose;
          pose.i = i;
          pose.j = j;
          pose.s_m = 0.01 * (i + j);
          pose.q = pose_q(chain.dof(), i, j, d);
          direction.poses.push_back(pose);
        }
        direction.first_pose.push_back(static_cast<int>(direction.poses.size()));
      }
    }
    direction.feasible = planner::label_regions(feasible, direction.offsets_m);
    direction.guaranteed = planner::label_regions(in_Q, direction.offsets_m);
    const planner::OptimalPaths optimal = planner::optimal_approach_paths(in_Q, study.grid);
    direction.mec = optimal.mec;
    direction.inscribed = optimal.inscribed;
    analysis.directions.push_back(std::move(direction));
  }
  return analysis;
}

}  // namespace dockplan::testing
