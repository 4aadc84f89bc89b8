// PlanLookup on a small analysis: nearest direction, bound, offsets, nominal pose, bad queries.

#include "dockplan/planner/plan_lookup.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "small_analysis.hpp"

namespace dockplan {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class PlanLookupTest : public ::testing::Test {
 protected:
  solver::KinematicChain chain = testing::reference_chain();
  planner::Analysis analysis = testing::small_analysis(chain);
  planner::PlanLookup lookup{analysis, chain};
};

TEST_F(PlanLookupTest, ExactDirectionGivesOptimalPathsAndNominalPose) {
  const planner::PlanAnswer answer = lookup.answer(testing::query(180 * kDeg, 0.0));
  ASSERT_EQ(answer.status, planner::PlanStatus::kOk) << answer.message;
  EXPECT_NEAR(answer.heading_rad, std::numbers::pi, 1e-12);
  EXPECT_NEAR(answer.direction_error_rad, 0.0, 1e-7);
  ASSERT_TRUE(answer.inscribed && answer.mec);
  // The metric cone is symmetric: both centres at the grid centre; the nearest path outside Q is
  // at (±0.2, ±0.1) or (±0.1, ±0.2), sqrt(0.05) m away.
  EXPECT_NEAR(answer.inscribed->u_m, 0.0, 1e-12);
  EXPECT_NEAR(answer.inscribed->v_m, 0.0, 1e-12);
  EXPECT_NEAR(answer.inscribed->guaranteed_offset_m, std::sqrt(0.05), 1e-9);
  EXPECT_NEAR(answer.mec->u_m, 0.0, 1e-12);
  EXPECT_NEAR(answer.mec->radius_m, 0.2, 1e-9);
  ASSERT_TRUE(answer.nominal);
  const solver::JointVector q = testing::pose_q(chain.dof(), 2, 2, 0);
  ASSERT_EQ(static_cast<int>(answer.nominal->q.size()), chain.dof());
  for (int k = 0; k < chain.dof(); ++k) EXPECT_DOUBLE_EQ(answer.nominal->q[k], q[k]);
  EXPECT_DOUBLE_EQ(answer.nominal->s_m, 0.04);
  EXPECT_TRUE(answer.nominal->X_DT.isApprox(chain.X_RT(q), 1e-12));
  EXPECT_EQ(answer.model_name, chain.model_name());
  EXPECT_EQ(answer.study_name, "small");
  EXPECT_EQ(answer.joint_names.size(), static_cast<std::size_t>(chain.dof()));
  EXPECT_FALSE(answer.at_offset);
}

TEST_F(PlanLookupTest, NearbyDirectionUsesNearestAnalysedOne) {
  const planner::PlanAnswer answer = lookup.answer(testing::query(-178 * kDeg, 0.0));
  ASSERT_EQ(answer.status, planner::PlanStatus::kOk) << answer.message;
  EXPECT_NEAR(answer.heading_rad, std::numbers::pi, 1e-12);
  EXPECT_NEAR(answer.direction_error_rad, 2 * kDeg, 1e-9);
}

TEST_F(PlanLookupTest, DirectionBeyondBoundIsOutsideStudy) {
  const planner::PlanAnswer answer = lookup.answer(testing::query(195 * kDeg, 0.0));
  EXPECT_EQ(answer.status, planner::PlanStatus::kOutsideStudy);
  EXPECT_NE(answer.message.find("direction error"), std::string::npos) << answer.message;
}

TEST_F(PlanLookupTest, EmptyGuaranteedRegionHasNoPose) {
  const planner::PlanAnswer answer =
      lookup.answer(testing::query(210 * kDeg, 0.0, Eigen::Vector2d(0, 0)));
  EXPECT_EQ(answer.status, planner::PlanStatus::kNoGuaranteedRegion);
  EXPECT_FALSE(answer.nominal);
  EXPECT_FALSE(answer.inscribed);
  ASSERT_TRUE(answer.at_offset);
  EXPECT_DOUBLE_EQ(answer.at_offset->metric_mps, 0.05);
  EXPECT_FALSE(answer.at_offset->in_guaranteed_region);
}

TEST_F(PlanLookupTest, OffsetIsAssessedAtNearestGridPath) {
  const auto at = [&](double u, double v) {
    return *lookup.answer(testing::query(180 * kDeg, 0.0, Eigen::Vector2d(u, v)))
                .at_offset;
  };
  const planner::OffsetAssessment inside = at(0.11, -0.02);
  EXPECT_TRUE(inside.on_grid);
  EXPECT_NEAR(inside.u_m, 0.1, 1e-12);
  EXPECT_NEAR(inside.v_m, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(inside.metric_mps, 0.30);
  EXPECT_TRUE(inside.in_guaranteed_region);
  const planner::OffsetAssessment edge = at(0.2, 0.1);
  EXPECT_DOUBLE_EQ(edge.metric_mps, 0.10);
  EXPECT_FALSE(edge.in_guaranteed_region);
  const planner::OffsetAssessment off = at(0.8, 0.0);
  EXPECT_FALSE(off.on_grid);
  EXPECT_DOUBLE_EQ(off.metric_mps, 0.0);
  EXPECT_FALSE(off.in_guaranteed_region);
}

TEST_F(PlanLookupTest, MecNominalPoseIsAvailable) {
  const planner::PlanAnswer answer = lookup.answer(
      testing::query(180 * kDeg, 0.0, std::nullopt, planner::NominalPath::kMec));
  ASSERT_EQ(answer.status, planner::PlanStatus::kOk);
  ASSERT_TRUE(answer.nominal);
  EXPECT_NEAR(answer.nominal->u_m, 0.0, 1e-12);
}

TEST_F(PlanLookupTest, BadQueriesNameTheField) {
  const auto message = [&](planner::PlanQuery query) {
    const planner::PlanAnswer answer = lookup.answer(query);
    EXPECT_EQ(answer.status, planner::PlanStatus::kBadRequest);
    return answer.message;
  };
  EXPECT_NE(message(testing::query(std::nan(""), 0.0)).find("heading_rad = nan"),
            std::string::npos);
  EXPECT_NE(message(testing::query(7.0, 0.0)).find("heading_rad = 7"), std::string::npos);
  EXPECT_NE(message(testing::query(3.0, 1.6)).find("pitch_rad = 1.6"), std::string::npos);
  EXPECT_NE(message(testing::query(3.0, 0.0, Eigen::Vector2d(0.0, INFINITY)))
                .find("offset_m[1]"),
            std::string::npos);
}

TEST_F(PlanLookupTest, ChainOfAnotherModelIsRejected) {
  planner::Analysis wrong = analysis;
  wrong.joint_names.pop_back();
  EXPECT_THROW(planner::PlanLookup(wrong, chain), std::invalid_argument);
}

}  // namespace
}  // namespace dockplan
