// Path prediction against analytic answers: offsets, along-path position, lateral velocity, time to
// capture (bounded), predicted offsets at capture plus latency, and the analysis at the path.

#include "dockplan/planner/docking/path_prediction.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "servo_fixture.hpp"

namespace dockplan::planner::docking {
namespace {

using testing::reference_point;
using testing::servo_analysis;
using testing::servo_direction;

VehicleEstimate estimate_at(double u, double v, double s, double u_rate, double v_rate,
                            double approach) {
  const solver::ApproachDirection d = servo_direction();
  VehicleEstimate e;
  e.valid = true;
  e.p_m = reference_point() + u * d.h() + v * d.w() + s * d.d();
  e.v_mps = u_rate * d.h() + v_rate * d.w() + approach * d.d();
  e.P_vv = 1e-4 * Eigen::Matrix3d::Identity();
  return e;
}

TEST(PathPrediction, AVehicleOnAKnownLineWithKnownDrift) {
  const DirectionAnalysis& direction = servo_analysis().directions[0];
  const VehicleEstimate e = estimate_at(0.05, -0.02, -3.0, 0.04, -0.01, 0.5);
  const double s_grasp = -1.0, latency = 0.2;
  const PathPrediction p = predict_path(e, servo_direction(), reference_point(), s_grasp, latency, direction);
  EXPECT_NEAR(p.u_m, 0.05, 1e-12);
  EXPECT_NEAR(p.v_m, -0.02, 1e-12);
  EXPECT_NEAR(p.s_m, -3.0, 1e-12);
  EXPECT_NEAR(p.u_rate_mps, 0.04, 1e-12);
  EXPECT_NEAR(p.v_rate_mps, -0.01, 1e-12);
  EXPECT_NEAR(p.lateral_speed_mps, std::hypot(0.04, 0.01), 1e-12);
  EXPECT_NEAR(p.lateral_speed_std_mps, 0.01, 1e-12);
  EXPECT_NEAR(p.approach_speed_mps, 0.5, 1e-12);
  EXPECT_NEAR(p.distance_to_grasp_m, 2.0, 1e-12);
  EXPECT_NEAR(p.time_to_capture_s, 4.0, 1e-12);
  EXPECT_NEAR(p.horizon_s, 4.2, 1e-12);
  EXPECT_NEAR(p.predicted_u_m, 0.05 + 0.04 * 4.2, 1e-12);
  EXPECT_NEAR(p.predicted_v_m, -0.02 - 0.01 * 4.2, 1e-12);
  // The nearest grid path of (0.05, -0.02) is (0.1, 0) or (0, 0): within half a step of one.
  EXPECT_TRUE(p.current.on_grid);
  EXPECT_TRUE(p.current.in_guaranteed_region);
  EXPECT_GT(p.current.metric_mps, 0.05);
}

TEST(PathPrediction, PositionOnlyPredictsTheCurrentPath) {
  const DirectionAnalysis& direction = servo_analysis().directions[0];
  PredictionOptions options;
  options.model = PredictionModel::kPositionOnly;
  const VehicleEstimate e = estimate_at(0.05, -0.02, -3.0, 0.04, -0.01, 0.5);
  const PathPrediction p = predict_path(e, servo_direction(), reference_point(), -1.0, 0.2, direction, options);
  EXPECT_NEAR(p.predicted_u_m, 0.05, 1e-12);
  EXPECT_NEAR(p.predicted_v_m, -0.02, 1e-12);
  EXPECT_EQ(p.drift_horizon_s, 0.0);
  // The rest is judged as before: the lateral speed for the safety check, the time to capture.
  EXPECT_NEAR(p.lateral_speed_mps, std::hypot(0.04, 0.01), 1e-12);
  EXPECT_NEAR(p.time_to_capture_s, 4.0, 1e-12);
  EXPECT_NEAR(p.horizon_s, 4.2, 1e-12);
}

TEST(PathPrediction, TimeToCaptureIsBounded) {
  const DirectionAnalysis& direction = servo_analysis().directions[0];
  PredictionOptions options;
  options.max_capture_time_s = 3.0;
  const auto predict = [&](double approach, double s) {
    return predict_path(estimate_at(0, 0, s, 0.1, 0, approach), servo_direction(), reference_point(), -1.0,
                        0.0, direction, options);
  };
  EXPECT_NEAR(predict(0.1, -3.0).time_to_capture_s, 3.0, 1e-12);    // slow: 20 s, bounded
  EXPECT_NEAR(predict(-0.3, -3.0).time_to_capture_s, 3.0, 1e-12);   // receding
  EXPECT_NEAR(predict(0.5, -0.5).time_to_capture_s, 0.0, 1e-12);    // already past the grasp point
  EXPECT_NEAR(predict(0.1, -3.0).predicted_u_m, 0.3, 1e-12);
}

TEST(PathPrediction, TheAnalysisAtTheCurrentPath) {
  const DirectionAnalysis& direction = servo_analysis().directions[0];
  const int n = static_cast<int>(direction.offsets_m.size());
  const GridPathAssessment centre = assess_grid_path(direction, 0.0, 0.0);
  EXPECT_EQ(centre.path_index, (n / 2) * n + n / 2);
  EXPECT_DOUBLE_EQ(centre.metric_mps, direction.metric_mps[static_cast<std::size_t>(centre.path_index)]);
  EXPECT_TRUE(centre.in_guaranteed_region);
  const GridPathAssessment edge = assess_grid_path(direction, 0.4, 0.0);  // on the grid, m = 0
  EXPECT_TRUE(edge.on_grid);
  EXPECT_FALSE(edge.in_guaranteed_region);
  const GridPathAssessment outside = assess_grid_path(direction, 0.9, 0.0);
  EXPECT_FALSE(outside.on_grid);
  EXPECT_EQ(outside.metric_mps, 0.0);
  EXPECT_FALSE(outside.in_guaranteed_region);
  EXPECT_FALSE(assess_grid_path(direction, NAN, 0.0).on_grid);
}

}  // namespace
}  // namespace dockplan::planner::docking
