#include "dockplan/planner/docking/vehicle_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "dockplan/planner/docking/vehicle_state.hpp"

namespace dockplan::planner::docking {
namespace {

void require_positive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("EstimatorOptions::") + name + " = " +
                                std::to_string(value) + ": must be finite and > 0");
  }
}

// The sample's position covariance, symmetrised, floored at the configured standard deviation.
Eigen::Matrix3d position_covariance(const VehicleStateSample& s, double floor_m) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = s.covariance[static_cast<std::size_t>(r * 6 + c)];
  }
  R = 0.5 * (R + R.transpose()).eval();
  R.diagonal() = R.diagonal().cwiseMax(floor_m * floor_m);
  return R;
}

}  // namespace

VehicleEstimator::VehicleEstimator(const EstimatorOptions& options) : options_(options) {
  require_positive(options.acceleration_psd, "acceleration_psd");
  require_positive(options.position_std_floor_m, "position_std_floor_m");
  require_positive(options.velocity_std_mps, "velocity_std_mps");
  require_positive(options.initial_velocity_std_mps, "initial_velocity_std_mps");
  require_positive(options.gate_chi2, "gate_chi2");
  if (options.restart_after_gated < 1) {
    throw std::invalid_argument("EstimatorOptions::restart_after_gated = " +
                                std::to_string(options.restart_after_gated) + ": must be >= 1");
  }
  if (!(options.latency_smoothing > 0.0 && options.latency_smoothing <= 1.0)) {
    throw std::invalid_argument("EstimatorOptions::latency_smoothing = " +
                                std::to_string(options.latency_smoothing) + ": must be in (0, 1]");
  }
}

void VehicleEstimator::reset() {
  initialised_ = false;
  consecutive_gated_ = 0;
  updates_ = 0;
  latency_s_ = 0.0;
}

void VehicleEstimator::propagate(double dt, Vector6* x, Matrix6* P) const {
  if (dt <= 0.0) return;
  x->head<3>() += dt * x->tail<3>();
  Matrix6 F = Matrix6::Identity();
  F.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
  const double q = options_.acceleration_psd;
  Matrix6 Q = Matrix6::Zero();
  Q.topLeftCorner<3, 3>().diagonal().setConstant(q * dt * dt * dt / 3.0);
  Q.topRightCorner<3, 3>().diagonal().setConstant(q * dt * dt / 2.0);
  Q.bottomLeftCorner<3, 3>().diagonal().setConstant(q * dt * dt / 2.0);
  Q.bottomRightCorner<3, 3>().diagonal().setConstant(q * dt);
  *P = F * (*P) * F.transpose() + Q;
}

void VehicleEstimator::initialise(const VehicleStateSample& s, const Eigen::Matrix3d& R) {
  x_.head<3>() = s.p_DV;
  x_.tail<3>() = s.has_velocity ? s.v_DV_mps : Eigen::Vector3d::Zero();
  P_.setZero();
  P_.topLeftCorner<3, 3>() = R;
  const double sv = s.has_velocity ? options_.velocity_std_mps : options_.initial_velocity_std_mps;
  P_.bottomRightCorner<3, 3>().diagonal().setConstant(sv * sv);
  t_ = s.stamp_s;
  initialised_ = true;
  consecutive_gated_ = 0;
}

EstimatorUpdate VehicleEstimator::update(const VehicleStateSample& s, double receive_time_s) {
  if (std::isfinite(receive_time_s)) {
    const double latency = std::max(0.0, receive_time_s - s.stamp_s);
    latency_s_ = updates_ == 0 && !initialised_
                     ? latency
                     : latency_s_ + options_.latency_smoothing * (latency - latency_s_);
  }
  const Eigen::Matrix3d R = position_covariance(s, options_.position_std_floor_m);
  if (!initialised_) {
    initialise(s, R);
    return EstimatorUpdate::kInitialised;
  }
  // A sample from before the filter's time (a slower source's latency): carry it forward along
  // the estimated velocity, its covariance grown by the velocity uncertainty over that gap.
  const double age = t_ - s.stamp_s;
  Eigen::Vector3d z = s.p_DV;
  Eigen::Matrix3d Rz = R;
  if (age > 0.0) {
    z += age * x_.tail<3>();
    Rz += age * age * P_.bottomRightCorner<3, 3>();
  } else {
    propagate(-age, &x_, &P_);
    t_ = s.stamp_s;
  }
  const bool with_velocity = s.has_velocity && age <= 0.0;
  const int m = with_velocity ? 6 : 3;
  Eigen::Matrix<double, 6, 1> y = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
  y.head<3>() = z - x_.head<3>();
  S.topLeftCorner<3, 3>() = P_.topLeftCorner<3, 3>() + Rz;
  // The gate judges the position innovation alone: an outlier fix is a position outlier.
  const Eigen::LDLT<Eigen::Matrix3d> S_pos(S.topLeftCorner<3, 3>());
  const double d2 = y.head<3>().dot(S_pos.solve(y.head<3>()));
  if (!(d2 <= options_.gate_chi2)) {
    ++gated_;
    if (++consecutive_gated_ >= options_.restart_after_gated) {
      ++restarts_;
      initialise(s, R);
      return EstimatorUpdate::kRestarted;
    }
    return EstimatorUpdate::kGated;
  }
  consecutive_gated_ = 0;
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  H.topLeftCorner<3, 3>().setIdentity();
  if (with_velocity) {
    H.bottomRightCorner<3, 3>().setIdentity();
    y.tail<3>() = s.v_DV_mps - x_.tail<3>();
    S.topRightCorner<3, 3>() = P_.topRightCorner<3, 3>();
    S.bottomLeftCorner<3, 3>() = P_.bottomLeftCorner<3, 3>();
    const double sv2 = options_.velocity_std_mps * options_.velocity_std_mps;
    S.bottomRightCorner<3, 3>() =
        P_.bottomRightCorner<3, 3>() + sv2 * Eigen::Matrix3d::Identity();
  }
  // K = P Hᵀ S⁻¹ over the m measured rows (H selects rows, so P Hᵀ is P's first m columns).
  const auto Sm = S.topLeftCorner(m, m);
  const Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6> PHt_T = P_.leftCols(m).transpose();
  const Eigen::LDLT<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>> ldlt(Sm);
  const Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> K = ldlt.solve(PHt_T).transpose();
  x_ += K * y.head(m);
  const Matrix6 I_KH = Matrix6::Identity() - K * H.topRows(m);
  // Joseph form: stays symmetric positive semi-definite under round-off.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> Rm =
      S.topLeftCorner(m, m) - (H.topRows(m) * P_ * H.topRows(m).transpose());
  P_ = I_KH * P_ * I_KH.transpose() + K * Rm * K.transpose();
  ++updates_;
  return EstimatorUpdate::kUpdated;
}

VehicleEstimate VehicleEstimator::predict(double t_s) const {
  VehicleEstimate e;
  if (!initialised_) return e;
  Vector6 x = x_;
  Matrix6 P = P_;
  const double dt = std::isfinite(t_s) ? t_s - t_ : 0.0;
  propagate(dt, &x, &P);
  e.valid = true;
  e.stamp_s = dt > 0.0 ? t_s : t_;
  e.p_m = x.head<3>();
  e.v_mps = x.tail<3>();
  e.P_pp = P.topLeftCorner<3, 3>();
  e.P_vv = P.bottomRightCorner<3, 3>();
  e.latency_s = latency_s_;
  return e;
}

}  // namespace dockplan::planner::docking
