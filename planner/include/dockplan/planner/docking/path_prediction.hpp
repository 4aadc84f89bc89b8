#pragma once
// Prediction: where on the projection plane of the approach direction the
// vehicle is and drifts to, when it will reach the grasp point, and which grid path of the
// analysis that is (its metric m(P) and Q membership).

#include <Eigen/Core>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/docking/vehicle_estimator.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"

namespace dockplan::planner::docking {

/// What the predicted path at capture is extrapolated from.
enum class PredictionModel {
  /// The vehicle's estimated lateral velocity carries its path forward to the capture instant.
  kVelocity,
  /// The path the vehicle is on now is the predicted path (the paper's servoing: the docking pose
  /// of the current position; velocity-based prediction is its future work).
  kPositionOnly,
};

/// Settings of predict_path(); defaults in brackets.
struct PredictionOptions {
  /// Upper bound of the expected time to capture, s [10]: a vehicle barely approaching (or
  /// receding) would otherwise predict the drift of minutes ahead.
  double max_capture_time_s = 10.0;
  /// Approach speeds below this count as not approaching (time to capture = the bound), m/s
  /// [0.02].
  double min_approach_speed_mps = 0.02;
  /// The drift is extrapolated only as far ahead as its 1σ stays below this, m [0: as far as the
  /// horizon]: the lateral offset is predicted over min(horizon, this / lateral_speed_std_mps).
  /// A position-only 1 Hz source knows the drift to ~0.07 m/s; extrapolated 4 s ahead that is a
  /// path 0.3 m off, farther than not predicting at all.
  double max_drift_std_m = 0.0;
  /// [kVelocity]; kPositionOnly predicts the current path (drift_horizon_s = 0).
  PredictionModel model = PredictionModel::kVelocity;
};

/// The grid path of a direction analysis nearest an offset (u, v).
struct GridPathAssessment {
  int path_index = -1;       ///< flat index i·n + j of the nearest grid path (-1: empty grid)
  bool on_grid = false;      ///< (u, v) lies within the grid (± half a step)
  double metric_mps = 0.0;   ///< m(P) there, m/s (0 off the grid)
  bool in_guaranteed_region = false;  ///< that path is in Q (false off the grid)
};

/// The nearest grid path of (u_m, v_m) in direction (offsets_m, metric_mps, guaranteed).
GridPathAssessment assess_grid_path(const DirectionAnalysis& direction, double u_m, double v_m);

/// The vehicle relative to one approach direction, and its predicted path at capture.
struct PathPrediction {
  double u_m = 0.0, v_m = 0.0;  ///< current path offsets (along h, w), m
  double s_m = 0.0;             ///< current along-path position of the grasp point, m
  double u_rate_mps = 0.0, v_rate_mps = 0.0;  ///< lateral velocity in the projection plane, m/s
  double lateral_speed_mps = 0.0;  ///< |(u̇, v̇)|, m/s
  /// 1σ of lateral_speed_mps from the filter's velocity covariance (projected on h, w), m/s.
  double lateral_speed_std_mps = 0.0;
  double approach_speed_mps = 0.0;  ///< d·v: speed along the travel direction, m/s
  double distance_to_grasp_m = 0.0;  ///< s_grasp − s: along-path distance still to go, m
  double time_to_capture_s = 0.0;  ///< distance / approach speed, in [0, max_capture_time_s]
  double horizon_s = 0.0;          ///< time_to_capture_s + latency: how far ahead u, v are predicted
  /// How far ahead the drift is extrapolated: horizon_s, or less (PredictionOptions::
  /// max_drift_std_m), s.
  double drift_horizon_s = 0.0;
  double predicted_u_m = 0.0, predicted_v_m = 0.0;  ///< path offsets at capture, m
  GridPathAssessment current;  ///< the analysis at the current path (u_m, v_m)
};

/// Predicts from an estimate (already extrapolated to now) for direction d with DS reference point
/// p_DR, a grasp at along-path s_grasp_m and the pipeline latency latency_s (s, >= 0): the path
/// (u, v) at now + time to capture + latency, assuming the lateral velocity stays constant.
/// direction_analysis gives m(P) and Q of the current path.
PathPrediction predict_path(const VehicleEstimate& estimate, const solver::ApproachDirection& d,
                            const Eigen::Vector3d& p_DR, double s_grasp_m, double latency_s,
                            const DirectionAnalysis& direction_analysis,
                            const PredictionOptions& options = {});

}  // namespace dockplan::planner::docking
