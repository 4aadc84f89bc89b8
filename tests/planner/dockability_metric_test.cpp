#include "dockplan/planner/dockability_metric.hpp"

#include <limits>
#include <stdexcept>

#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "dockplan/planner/dockability_analysis.hpp"

namespace dockplan::planner {
namespace {

using solver::JointVector;

// A hand-made map: per path, a list of poses from a function of the offsets (u, v).
struct Map {
  int n = 0;
  double step = 0.1;
  std::vector<int> first{0};
  std::vector<JointVector> q;
  PoseGridView view() const { return {n, first, q}; }
};

Map make_map(int n, double step,
             const std::function<std::vector<JointVector>(int i, int j, double u, double v)>& poses) {
  Map map;
  map.n = n;
  map.step = step;
  const double extent = step * (n - 1) / 2.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (const auto& q : poses(i, j, -extent + step * i, -extent + step * j)) map.q.push_back(q);
      map.first.push_back(static_cast<int>(map.q.size()));
    }
  }
  return map;
}

JointVector vec2(double a, double b) {
  JointVector q(2);
  q << a, b;
  return q;
}

TransferTime velocity_only(double v0, double v1) {
  return TransferTime(vec2(v0, v1), vec2(1.0, 1.0), {false, false}, false);
}

TEST(MetricNeighbours, StrictlyInsideSafetyDistance) {
  EXPECT_EQ(metric_neighbours(0.1, 0.25).size(), 20u);
  // 0.1 / 0.025 = 4 up to rounding: the four neighbours at exactly d_th are excluded.
  const auto fine = metric_neighbours(0.025, 0.10);
  EXPECT_EQ(fine.size(), 44u);
  for (const auto& [di, dj] : fine) EXPECT_LT(di * di + dj * dj, 16);
}

TEST(DockabilityMetric, IsolatedFeasiblePathHasZero) {
  const Map map = make_map(5, 0.1, [](int i, int j, double, double) {
    return (i == 2 && j == 2) ? std::vector<JointVector>{vec2(0.1, 0.2)} : std::vector<JointVector>{};
  });
  const auto result = dockability_metric(map.view(), 0.1, 0.25, velocity_only(1.0, 1.0));
  EXPECT_EQ(result.metric_mps[12], 0.0);
  EXPECT_EQ(result.best_pose[12], 0);
  EXPECT_EQ(result.best_pose[0], -1);
}

TEST(DockabilityMetric, UniformRampGivesClosedForm) {
  // q_0 = c·u: t_AP = c·step·|di| / v0, v_A = step·√(di²+dj²) / t_AP >= v0 / c, equality at dj = 0.
  const double c = 2.0, v0 = 0.8;
  const Map map = make_map(9, 0.1, [&](int, int, double u, double) {
    return std::vector<JointVector>{vec2(c * u, 0.3)};
  });
  const auto result = dockability_metric(map.view(), 0.1, 0.25, velocity_only(v0, 1.0));
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      const bool interior = i >= 2 && i <= 6 && j >= 2 && j <= 6;
      EXPECT_NEAR(result.metric_mps[i * 9 + j], interior ? v0 / c : 0.0, 1e-12) << i << "," << j;
    }
  }
}

TEST(DockabilityMetric, DiagonalRampGivesClosedForm) {
  // q_0 = c·(u + v): v_A = v0·√(di²+dj²) / (c·|di + dj|), smallest on the diagonal: v0 / (c·√2).
  const double c = 1.5, v0 = 0.6;
  const Map map = make_map(9, 0.1, [&](int, int, double u, double v) {
    return std::vector<JointVector>{vec2(c * (u + v), 0.0)};
  });
  const auto result = dockability_metric(map.view(), 0.1, 0.25, velocity_only(v0, 1.0));
  EXPECT_NEAR(result.metric_mps[4 * 9 + 4], v0 / (c * std::sqrt(2.0)), 1e-12);
}

TEST(DockabilityMetric, BestPolicyKeepsTheBestPoseAndFastestNeighbourPose) {
  // Two branches everywhere: a steep one (q_0 = 10·u) and a flat one (q_0 = u + 5).
  const Map map = make_map(9, 0.1, [](int, int, double u, double) {
    return std::vector<JointVector>{vec2(10.0 * u, 0.0), vec2(u + 5.0, 0.0)};
  });
  const auto result = dockability_metric(map.view(), 0.1, 0.25, velocity_only(1.0, 1.0));
  const int centre = 4 * 9 + 4;
  EXPECT_NEAR(result.metric_mps[centre], 1.0, 1e-12);
  EXPECT_EQ(result.best_pose[centre], map.first[centre] + 1);
}

TEST(DockabilityMetric, InfeasibleNeighbourCapsAtZero) {
  const Map map = make_map(9, 0.1, [](int i, int j, double u, double) {
    if (i == 5 && j == 6) return std::vector<JointVector>{};
    return std::vector<JointVector>{vec2(u, 0.0)};
  });
  const auto result = dockability_metric(map.view(), 0.1, 0.25, velocity_only(1.0, 1.0));
  EXPECT_EQ(result.metric_mps[4 * 9 + 4], 0.0);  // (5, 6) is within 0.25 m of (4, 4)
  EXPECT_NEAR(result.metric_mps[3 * 9 + 3], 1.0, 1e-12);  // (5, 6) is 0.36 m from (3, 3)
}

TEST(TransferTime, RestToRestClosedForm) {
  const TransferTime accel(vec2(0.8, 1.0), vec2(2.0, 2.0), {false, false}, true);
  EXPECT_NEAR(accel.joint_time(0, 1.0), 1.0 / 0.8 + 0.8 / 2.0, 1e-12);  // trapezoid
  EXPECT_NEAR(accel.joint_time(0, -0.1), 2.0 * std::sqrt(0.1 / 2.0), 1e-12);  // triangle
  // Continuous at the switch |dq| = v²/a.
  EXPECT_NEAR(accel.joint_time(0, 0.32), 2.0 * std::sqrt(0.32 / 2.0), 1e-12);
  EXPECT_NEAR(accel(vec2(0, 0), vec2(1.0, 0.1)), 1.0 / 0.8 + 0.4, 1e-12);
  const TransferTime velocity(vec2(0.8, 1.0), vec2(2.0, 2.0), {false, false}, false);
  EXPECT_NEAR(velocity(vec2(0, 0), vec2(1.0, 0.1)), 1.25, 1e-12);
  // Accelerating takes time: the accel-aware metric is never higher.
  EXPECT_GT(accel(vec2(0, 0), vec2(0.05, 0.0)), velocity(vec2(0, 0), vec2(0.05, 0.0)));
}

TEST(TransferTime, ContinuousJointsWrap) {
  const TransferTime wrap(vec2(1.0, 1.0), vec2(1.0, 1.0), {true, false}, false);
  EXPECT_NEAR(wrap(vec2(3.1, 0.0), vec2(-3.1, 0.0)), 2.0 * M_PI - 6.2, 1e-12);
}

TEST(ContinuousBranch, FollowsTheBranchOfTheCentre) {
  // The root (centre) takes the pose nearest mid-range (branch near 0); neighbours follow it even
  // where the other branch would be nearer mid-range.
  const Map map = make_map(5, 0.1, [](int, int, double u, double) {
    return std::vector<JointVector>{vec2(3.0 + u, 0.0), vec2(-0.2 + 5.0 * u, 0.0)};
  });
  const auto chosen = select_continuous_branch(map.view(), vec2(0.0, 0.0), velocity_only(1.0, 1.0));
  for (int k = 0; k < 25; ++k) EXPECT_EQ(chosen[k], map.first[k] + 1) << k;
}


// A continuous joint's limits are ±inf: their midpoint was NaN, and std::max(t, NaN) dropped the
// joint from every transfer time, so the continuity policy's root ignored it.
solver::KinematicChain slew_and_shoulder() {
  const double inf = std::numeric_limits<double>::infinity();
  solver::Joint slew{"slew", solver::JointType::kContinuous, Eigen::Vector3d::UnitZ(),
                     Eigen::Isometry3d::Identity(), {-inf, inf, 1.0, 1.0}};
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  X_PJ.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  solver::Joint shoulder{"shoulder", solver::JointType::kRevolute, Eigen::Vector3d::UnitY(), X_PJ,
                         {0.0, 2.0, 1.0, 1.0}};
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();
  X_LT.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
  return solver::KinematicChain("two", "root", "tip", {slew, shoulder}, X_LT);
}

TEST(ContinuousBranch, MidRangeOfAContinuousJointIsZero) {
  const JointVector mid = mid_range(slew_and_shoulder());
  EXPECT_EQ(mid[0], 0.0);
  EXPECT_EQ(mid[1], 1.0);
}

TEST(ContinuousBranch, RootPoseCountsTheContinuousJoint) {
  // Every path has the same two poses: slew 3.0 (first) and slew 0.1 with the shoulder 0.5 from
  // mid-range. Nearest mid-range over both joints is the second; with the slew dropped it was the
  // first.
  const solver::KinematicChain chain = slew_and_shoulder();
  Study study;
  study.grid = {.extent_m = 0.1, .step_m = 0.1, .n = 3};
  study.d_th_m = 0.15;
  study.v_th_mps = 0.0;
  study.branch_policy = BranchPolicy::kContinuity;
  DirectionAnalysis direction;
  direction.offsets_m = {-0.1, 0.0, 0.1};
  for (int k = 0; k < 9; ++k) {
    direction.first_pose.push_back(static_cast<int>(direction.poses.size()));
    direction.pose_count.push_back(2);
    for (const JointVector& q : {vec2(3.0, 1.0), vec2(0.1, 1.5)}) {
      AnalyzedPose pose;
      pose.i = k / 3;
      pose.j = k % 3;
      pose.q = q;
      pose.manipulability = 1.0;
      direction.poses.push_back(pose);
    }
  }
  direction.first_pose.push_back(static_cast<int>(direction.poses.size()));
  evaluate_direction(study, chain, &direction);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(direction.best_pose[static_cast<std::size_t>(k)], 2 * k + 1) << k;
}

TEST(TransferTime, NanDifferenceIsAnErrorNotADroppedJoint) {
  const TransferTime time = velocity_only(1.0, 1.0);
  EXPECT_THROW(time(vec2(std::nan(""), 0.0), vec2(0.0, 0.5)), std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::planner
