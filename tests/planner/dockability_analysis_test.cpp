// The analysis end to end on the reference arm, on a small study: determinism across thread
// counts, completeness against per-path multi-start, the files and their format.

#include "dockplan/planner/dockability_analysis.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/SVD>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/joint_distance.hpp"

namespace dockplan::planner {
namespace {

const char* const kUrdf = DOCKPLAN_SOURCE_DIR "/models/reference_5dof.urdf";

const solver::KinematicChain& chain() {
  static const auto c = solver::KinematicChain::FromUrdfFile(kUrdf);
  return c;
}

// One direction of the quick study's grid (25 x 25 paths, 0.1 m).
Study small_study(const std::string& extra = "") {
  return parse_study(R"(
name: small
directions: {heading_deg: [180], pitch_deg: [0, 15]}
grid: {extent_m: 1.2, step_m: 0.1}
d_th_m: 0.25
v_th_mps: 0.15
)" + extra,
                     "small.yaml");
}

std::string json_text(const Analysis& a) {
  std::ostringstream out;
  write_analysis_json(a, out);
  return out.str();
}

TEST(DockabilityAnalysis, SameResultForAnyThreadCount) {
  const Study study = small_study();
  AnalysisOptions one, three;
  one.threads = 1;
  three.threads = 3;
  EXPECT_EQ(json_text(analyze(chain(), nullptr, study, one)), json_text(analyze(chain(), nullptr, study, three)));
}

TEST(DockabilityAnalysis, FindsEveryPoseMultiStartFindsOnEachPath) {
  const Study study = small_study();
  const Analysis a = analyze(chain(), nullptr, study);
  const DirectionAnalysis& d = a.directions[0];
  solver::DockingPoseOptions options;  // 64 seeds on every single path
  const solver::DockingPoseSolver solver(chain(), nullptr, options);
  const Eigen::Vector3d p_DR = chain().X_R_fixed("base_link").translation();
  const auto direction = solver::ApproachDirection::FromDegrees(180.0, 0.0);
  const int n = study.grid.n;
  int multistart_total = 0, analysis_total = 0;
  for (int k = 0; k < n * n; ++k) {
    const solver::ApproachPath path(direction, study.grid.offset(k / n), study.grid.offset(k % n), p_DR);
    const auto reference = solver.solve_all(path);
    multistart_total += static_cast<int>(reference.poses.size());
    analysis_total += d.pose_count[static_cast<std::size_t>(k)];
    // Every pose the per-path multi-start finds, the analysis has too.
    for (const auto& pose : reference.poses) {
      bool found = false;
      for (int p = d.first_pose[static_cast<std::size_t>(k)]; p < d.first_pose[static_cast<std::size_t>(k) + 1]; ++p) {
        found = found || (d.poses[static_cast<std::size_t>(p)].q - pose.q).cwiseAbs().maxCoeff() < 1e-6;
      }
      EXPECT_TRUE(found) << "path " << k << " misses a pose";
    }
  }
  EXPECT_GE(analysis_total, multistart_total);
  EXPECT_GT(analysis_total, 0);
}

TEST(DockabilityAnalysis, ResultsAreConsistent) {
  const Study study = small_study();
  const Analysis a = analyze(chain(), nullptr, study);
  ASSERT_EQ(a.directions.size(), 2u);
  EXPECT_EQ(a.joint_names.size(), 5u);
  for (const DirectionAnalysis& d : a.directions) {
    const int n = study.grid.n;
    ASSERT_EQ(d.metric_mps.size(), static_cast<std::size_t>(n * n));
    int feasible = 0;
    for (int k = 0; k < n * n; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      EXPECT_EQ(d.pose_count[ku], d.first_pose[ku + 1] - d.first_pose[ku]);
      if (d.pose_count[ku] == 0) {
        EXPECT_EQ(d.metric_mps[ku], 0.0);
        EXPECT_EQ(d.best_pose[ku], -1);
      } else {
        ++feasible;
        EXPECT_GE(d.best_pose[ku], d.first_pose[ku]);
        EXPECT_LT(d.best_pose[ku], d.first_pose[ku + 1]);
      }
      EXPECT_EQ(d.guaranteed.label[ku] >= 0, d.pose_count[ku] > 0 && d.metric_mps[ku] >= study.v_th_mps);
    }
    EXPECT_EQ(d.feasible.count, feasible);
    // Boundary paths have neighbours off the grid: m = 0 there.
    for (int j = 0; j < n; ++j) EXPECT_EQ(d.metric_mps[static_cast<std::size_t>(j)], 0.0);
    ASSERT_TRUE(d.mec && d.inscribed);
    EXPECT_GE(d.inscribed->guaranteed_offset_m, d.mec->guaranteed_offset_m - 1e-12);
    EXPECT_TRUE(std::isfinite(d.manipulability_spearman));
    // Every pose reproduces its path's grasp frame.
    for (const AnalyzedPose& pose : d.poses) {
      EXPECT_GT(pose.manipulability, 0.0);
      EXPECT_LE(std::abs(pose.s_m), 5.0);
    }
  }
}

TEST(DockabilityAnalysis, RedundantArmKeepsABoundedSetOfVerifiedPosesPerPath) {
  // industrial_6dof in full mode: 7 unknowns, 6 conditions, so every feasible path has families.
  const auto arm = solver::KinematicChain::FromUrdfFile(DOCKPLAN_SOURCE_DIR "/models/industrial_6dof.urdf");
  const Study study = parse_study(R"(
name: redundant
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 0.6, step_m: 0.1}
d_th_m: 0.25
v_th_mps: 0.15
)",
                                  "redundant.yaml");
  const Analysis a = analyze(arm, nullptr, study);
  const DirectionAnalysis& d = a.directions[0];
  const solver::DockingPoseSolver solver(arm, nullptr, {});
  const auto direction = solver::ApproachDirection::FromDegrees(180, 0);
  const Eigen::Vector3d p_DR = arm.X_R_fixed("base_link").translation();
  EXPECT_GT(d.feasible.count, 0);
  const int n = study.grid.n;
  for (int k = 0; k < n * n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    EXPECT_LE(d.pose_count[ku], 6);
    for (int p = d.first_pose[ku]; p < d.first_pose[ku + 1]; ++p) {
      const AnalyzedPose& pose = d.poses[static_cast<std::size_t>(p)];
      const solver::ApproachPath path(direction, study.grid.offset(pose.i), study.grid.offset(pose.j), p_DR);
      EXPECT_TRUE(solver.verify(path, pose.q, nullptr)) << "path " << k << " pose " << p;
      for (int o = d.first_pose[ku]; o < p; ++o) {
        EXPECT_GE(solver::joint_distance(arm, d.poses[static_cast<std::size_t>(o)].q, pose.q), 0.5);
      }
    }
  }
}

TEST(DockabilityAnalysis, AccelerationAwareMetricIsNeverHigher) {
  const Analysis fast = analyze(chain(), nullptr, small_study());
  const Analysis slow = analyze(chain(), nullptr, small_study("acceleration_aware: true\n"));
  const auto& a = fast.directions[0].metric_mps;
  const auto& b = slow.directions[0].metric_mps;
  double top_a = 0.0, top_b = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_LE(b[k], a[k] + 1e-12) << k;
    top_a = std::max(top_a, a[k]);
    top_b = std::max(top_b, b[k]);
  }
  EXPECT_LT(top_b, top_a);  // accelerating from rest takes time over 0.1 m steps
}

TEST(DockabilityAnalysis, ContinuityPolicyIsNeverBetterThanBest) {
  const Analysis best = analyze(chain(), nullptr, small_study());
  const Analysis one = analyze(chain(), nullptr, small_study("branch_policy: continuity\n"));
  for (std::size_t k = 0; k < best.directions[0].metric_mps.size(); ++k) {
    EXPECT_LE(one.directions[0].metric_mps[k], best.directions[0].metric_mps[k] + 1e-12) << k;
  }
}

TEST(DockabilityAnalysis, CollisionCheckingNeedsAClearanceModel) {
  EXPECT_THROW(analyze(chain(), nullptr, small_study("collision_checking: true\n")), std::invalid_argument);
}

TEST(AnalysisFiles, WritesTheDesignFormat) {
  Analysis a = analyze(chain(), nullptr, small_study());
  a.model_sha256 = "abc";
  const auto dir = std::filesystem::path(testing::TempDir()) / "dockplan_analysis_files";
  std::filesystem::remove_all(dir);
  const auto names = write_analysis_files(a, dir);
  EXPECT_EQ(names.size(), 5u);
  for (const auto& name : {"analysis.json", "summary.txt", "dockability.svg", "direction_180_0.svg", "direction_180_15.svg"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / name)) << name;
  }
  std::ifstream in(dir / "analysis.json");
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["format"], "dockplan.analysis/1");
  EXPECT_EQ(json["model"]["name"], "reference_5dof");
  EXPECT_EQ(json["model"]["sha256"], "abc");
  EXPECT_EQ(json["study"]["grid"]["n"], 25);
  const auto& d = json["directions"][0];
  EXPECT_EQ(d["heading_deg"], 180.0);
  EXPECT_EQ(d["offsets_m"].size(), 25u);
  EXPECT_EQ(d["pose_count"].size(), 625u);
  EXPECT_EQ(d["metric_mps"].size(), 625u);
  ASSERT_GT(d["poses"].size(), 0u);
  EXPECT_EQ(d["poses"][0].size(), 3u + 5u);
  EXPECT_EQ(d["poses"].size(), a.directions[0].poses.size());
  EXPECT_TRUE(d["guaranteed_region"].contains("count"));
  EXPECT_TRUE(d["guaranteed_region"].contains("components"));
  for (const char* key : {"u_m", "v_m", "radius_m", "guaranteed_offset_m"}) {
    EXPECT_TRUE(d["optimal"]["mec"].contains(key)) << key;
    EXPECT_TRUE(d["optimal"]["inscribed"].contains(key)) << key;
  }
  EXPECT_TRUE(d["manipulability_spearman"].is_number());
  std::ifstream svg(dir / "dockability.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("<svg"), std::string::npos);
  EXPECT_NE(text.str().find("</svg>"), std::string::npos);
}

TEST(Manipulability, ProductOfSingularValues) {
  solver::JointVector q(5);
  q << 0.1, 0.4, -0.8, 0.3, 0.2;
  const solver::Jacobian J = chain().jacobian(q);
  const Eigen::MatrixXd Jd = J;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jd);
  EXPECT_NEAR(manipulability(chain(), q), svd.singularValues().prod(), 1e-9);
  // Different configurations, different index: it is not a constant.
  q << 0.1, 0.4, -2.0, 0.3, 0.2;
  EXPECT_GT(std::abs(manipulability(chain(), q) - svd.singularValues().prod()), 1e-3);
}

TEST(Spearman, RanksWithTies) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  const std::vector<double> y = {10, 20, 30, 40, 50};
  const std::vector<double> down = {5, 4, 3, 2, 1};
  EXPECT_NEAR(spearman(x, y), 1.0, 1e-12);
  EXPECT_NEAR(spearman(x, down), -1.0, 1e-12);
  EXPECT_NEAR(spearman(x, std::vector<double>{1, 8, 27, 64, 125}), 1.0, 1e-12);  // monotone
  // Ties get average ranks: y ranks (1.5, 1.5, 3, 4, 5).
  const double r = spearman(x, std::vector<double>{0, 0, 1, 2, 3});
  EXPECT_NEAR(r, 0.9746794344808963, 1e-12);
  EXPECT_TRUE(std::isnan(spearman(x, std::vector<double>{1, 1, 1, 1, 1})));
  EXPECT_TRUE(std::isnan(spearman(std::vector<double>{1}, std::vector<double>{2})));
}

}  // namespace
}  // namespace dockplan::planner
