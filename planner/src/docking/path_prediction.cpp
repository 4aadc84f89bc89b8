#include "dockplan/planner/docking/path_prediction.hpp"

#include <algorithm>
#include <cmath>

namespace dockplan::planner::docking {
namespace {

// Nearest grid coordinate index of x and whether x lies within half a step of it.
std::pair<int, bool> nearest_index(const std::vector<double>& offsets, double x) {
  const int n = static_cast<int>(offsets.size());
  if (n == 1) return {0, std::abs(x - offsets[0]) < 1e-9};
  const double step = offsets[1] - offsets[0];
  const double k = std::round((x - offsets.front()) / step);
  const int index = static_cast<int>(std::clamp(k, 0.0, static_cast<double>(n - 1)));
  return {index, std::abs(x - offsets[static_cast<std::size_t>(index)]) <= 0.5 * step * (1.0 + 1e-9)};
}

}  // namespace

GridPathAssessment assess_grid_path(const DirectionAnalysis& direction, double u_m, double v_m) {
  GridPathAssessment a;
  const int n = static_cast<int>(direction.offsets_m.size());
  if (n == 0 || !std::isfinite(u_m) || !std::isfinite(v_m)) return a;
  const auto [i, on_i] = nearest_index(direction.offsets_m, u_m);
  const auto [j, on_j] = nearest_index(direction.offsets_m, v_m);
  a.path_index = i * n + j;
  a.on_grid = on_i && on_j;
  if (!a.on_grid) return a;
  const auto k = static_cast<std::size_t>(a.path_index);
  a.metric_mps = direction.metric_mps[k];
  a.in_guaranteed_region = direction.guaranteed.label[k] >= 0;
  return a;
}

PathPrediction predict_path(const VehicleEstimate& e, const solver::ApproachDirection& d,
                            const Eigen::Vector3d& p_DR, double s_grasp_m, double latency_s,
                            const DirectionAnalysis& direction_analysis,
                            const PredictionOptions& options) {
  PathPrediction p;
  const Eigen::Vector3d r = e.p_m - p_DR;
  p.u_m = d.h().dot(r);
  p.v_m = d.w().dot(r);
  p.s_m = d.d().dot(r);
  p.u_rate_mps = d.h().dot(e.v_mps);
  p.v_rate_mps = d.w().dot(e.v_mps);
  p.lateral_speed_mps = std::hypot(p.u_rate_mps, p.v_rate_mps);
  // Variance of the speed along the lateral velocity's own direction (the delta method).
  Eigen::Matrix<double, 3, 2> B;
  B << d.h(), d.w();
  const Eigen::Matrix2d C = B.transpose() * e.P_vv * B;
  const Eigen::Vector2d dir = p.lateral_speed_mps > 1e-12
                                  ? Eigen::Vector2d(p.u_rate_mps, p.v_rate_mps) / p.lateral_speed_mps
                                  : Eigen::Vector2d(1.0, 0.0);
  p.lateral_speed_std_mps = std::sqrt(std::max(0.0, dir.dot(C * dir)));
  p.approach_speed_mps = d.d().dot(e.v_mps);
  p.distance_to_grasp_m = s_grasp_m - p.s_m;
  const double bound = options.max_capture_time_s;
  if (p.approach_speed_mps >= options.min_approach_speed_mps) {
    p.time_to_capture_s = std::clamp(p.distance_to_grasp_m / p.approach_speed_mps, 0.0, bound);
  } else {
    p.time_to_capture_s = p.distance_to_grasp_m > 0.0 ? bound : 0.0;
  }
  p.horizon_s = p.time_to_capture_s + std::max(0.0, latency_s);
  p.drift_horizon_s = options.model == PredictionModel::kPositionOnly ? 0.0 : p.horizon_s;
  if (options.model == PredictionModel::kVelocity && options.max_drift_std_m > 0.0 && p.lateral_speed_std_mps * p.horizon_s > options.max_drift_std_m) {
    p.drift_horizon_s = options.max_drift_std_m / p.lateral_speed_std_mps;
  }
  p.predicted_u_m = p.u_m + p.u_rate_mps * p.drift_horizon_s;
  p.predicted_v_m = p.v_m + p.v_rate_mps * p.drift_horizon_s;
  p.current = assess_grid_path(direction_analysis, p.u_m, p.v_m);
  return p;
}

}  // namespace dockplan::planner::docking
