// The IDL <-> planner conversions: wire-only validation and lossless round trips.

#include "dockplan/transport/plan_conversions.hpp"

#include <gtest/gtest.h>

#include "small_analysis.hpp"

namespace dockplan {
namespace {

TEST(PlanConversions, OffsetOfWrongSizeIsRejected) {
  msg::PlanRequest request;
  request.heading_rad(3.0);
  request.offset_m({0.1, 0.2, 0.3});
  planner::PlanQuery query;
  EXPECT_EQ(transport::ToPlanQuery(request, &query),
            "offset_m has 3 values: must have 0 (offset unknown) or 2 (u, v)");
  request.offset_m({0.1});
  EXPECT_NE(transport::ToPlanQuery(request, &query).find("offset_m has 1"), std::string::npos);
}

TEST(PlanConversions, UnknownNominalPathIsRejected) {
  msg::PlanRequest request;
  request.nominal_path(9);
  planner::PlanQuery query;
  EXPECT_NE(transport::ToPlanQuery(request, &query).find("nominal_path = 9"), std::string::npos);
}

TEST(PlanConversions, QueryRoundTrips) {
  const planner::PlanQuery query = testing::query(3.0, -0.2, Eigen::Vector2d(0.1, -0.3), planner::NominalPath::kMec);
  msg::PlanRequest request;
  transport::ToPlanRequest(query, &request);
  planner::PlanQuery back;
  ASSERT_EQ(transport::ToPlanQuery(request, &back), "");
  EXPECT_EQ(back.heading_rad, 3.0);
  EXPECT_EQ(back.pitch_rad, -0.2);
  ASSERT_TRUE(back.offset_m);
  EXPECT_EQ(*back.offset_m, Eigen::Vector2d(0.1, -0.3));
  EXPECT_EQ(back.nominal, planner::NominalPath::kMec);
}

TEST(PlanConversions, AnswerRoundTrips) {
  const solver::KinematicChain chain = testing::reference_chain();
  const planner::Analysis analysis = testing::small_analysis(chain);
  const planner::PlanLookup lookup(analysis, chain);
  const planner::PlanAnswer answer = lookup.answer(
      testing::query(3.1, 0.0, Eigen::Vector2d(0.1, 0.1)));
  ASSERT_EQ(answer.status, planner::PlanStatus::kOk);
  msg::PlanReply reply;
  transport::ToPlanReply(answer, &reply);
  const planner::PlanAnswer back = transport::ToPlanAnswer(reply);
  EXPECT_EQ(back.status, answer.status);
  EXPECT_EQ(back.heading_rad, answer.heading_rad);
  EXPECT_EQ(back.direction_error_rad, answer.direction_error_rad);
  ASSERT_TRUE(back.inscribed && back.mec && back.nominal && back.at_offset);
  EXPECT_EQ(back.inscribed->guaranteed_offset_m, answer.inscribed->guaranteed_offset_m);
  EXPECT_EQ(back.inscribed->in_region, answer.inscribed->in_region);
  EXPECT_EQ(back.mec->radius_m, answer.mec->radius_m);
  EXPECT_EQ(back.nominal->q, answer.nominal->q);
  EXPECT_TRUE(back.nominal->X_DT.isApprox(answer.nominal->X_DT, 1e-12));
  EXPECT_EQ(back.at_offset->metric_mps, answer.at_offset->metric_mps);
  EXPECT_EQ(back.at_offset->u_m, answer.at_offset->u_m);
  EXPECT_EQ(back.at_offset->on_grid, answer.at_offset->on_grid);
  EXPECT_EQ(back.joint_names, answer.joint_names);
  EXPECT_EQ(back.model_sha256, answer.model_sha256);
  EXPECT_EQ(back.study_name, "small");
}

TEST(PlanConversions, BusyHasItsOwnStatusOnTheWire) {
  planner::PlanAnswer answer;
  answer.status = planner::PlanStatus::kBusy;
  answer.message = "ask again later";
  msg::PlanReply reply;
  transport::ToPlanReply(answer, &reply);
  EXPECT_EQ(reply.status(), msg::PlanReply_Constants::BUSY);
  EXPECT_NE(reply.status(), msg::PlanReply_Constants::OUTSIDE_STUDY);
  EXPECT_EQ(transport::ToPlanAnswer(reply).status, planner::PlanStatus::kBusy);
}

TEST(PlanConversions, UnknownStatusByteBecomesInternalError) {
  msg::PlanReply reply;
  reply.status(77);
  const planner::PlanAnswer answer = transport::ToPlanAnswer(reply);
  EXPECT_EQ(answer.status, planner::PlanStatus::kInternalError);
  EXPECT_NE(answer.message.find("77"), std::string::npos);
}

}  // namespace
}  // namespace dockplan
