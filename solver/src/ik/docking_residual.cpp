#include "ik/docking_residual.hpp"

#include <algorithm>
#include <cmath>

namespace dockplan::solver::internal {
namespace {

// [v]×: the matrix of v × (.)
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Shared part of both forms: FK, Jacobian, the position rows and their derivative.
struct Evaluated {
  TipPose<double> pose;
  Jacobian Jg;
};

Evaluated evaluate(const KinematicChain& chain, const DockingTarget& target, const double* x,
                   double* r, double* J, int rows) {
  const int n = chain.dof();
  Evaluated e;
  chain.pose_and_jacobian(x, &e.pose, &e.Jg);
  if (target.held_joint >= 0) e.Jg.col(target.held_joint).setZero();
  Eigen::Map<Eigen::Vector3d>{r} = e.pose.p_RT - (target.p_DP + x[n] * target.d);
  if (J != nullptr) {
    Eigen::Map<Eigen::MatrixXd> jac(J, rows, n + 1);
    jac.topLeftCorner(3, n) = e.Jg.topRows<3>();
    jac.col(n).head<3>() = -target.d;
    jac.col(n).tail(rows - 3).setZero();
  }
  return e;
}

}  // namespace

void docking_ls_residual(const KinematicChain& chain, const DockingTarget& target, const double* x,
                         double* r, double* J) {
  const int n = chain.dof();
  const int rows = ls_rows(target.mode);
  const Evaluated e = evaluate(chain, target, x, r, J, rows);
  const Eigen::Matrix3d& X = e.pose.R_RT;
  // d x_k / dq_i = ω_i × x_k = -[x_k]× ω_i
  const int axes = target.mode == OrientationMode::kFull ? 3 : 1;
  for (int k = 0; k < axes; ++k) {
    const Eigen::Vector3d goal = target.mode == OrientationMode::kFull
                                     ? Eigen::Vector3d(target.R_DG.col(k))
                                     : Eigen::Vector3d(-target.d);
    Eigen::Map<Eigen::Vector3d>{r + 3 + 3 * k} = X.col(k) - goal;
    if (J != nullptr) {
      Eigen::Map<Eigen::MatrixXd> jac(J, rows, n + 1);
      jac.block(3 + 3 * k, 0, 3, n) = -skew(X.col(k)) * e.Jg.bottomRows<3>();
    }
  }
}

namespace {

// The constraint form of a target with a held joint: the full form's rows projected on the
// directions within the plane (unit normal n, b = n × d), where the turning joint cannot act.
void in_plane_constraints(const KinematicChain& chain, const DockingTarget& target, const double* x,
                          double* g, double* J) {
  const int n = chain.dof();
  const int rows = constraint_rows(target);
  double full[6];
  double full_jacobian[6 * (kMaxDof + 1)];
  const int full_rows = constraint_rows(target.mode);
  DockingTarget free = target;
  free.held_joint = -1;
  docking_constraints(chain, free, x, full, J != nullptr ? full_jacobian : nullptr);
  const Eigen::Vector3d& normal = target.plane_normal;
  const Eigen::Vector3d b = normal.cross(target.d);
  // Each in-plane row as a combination of the full form's rows.
  Eigen::Matrix<double, kInPlaneFullRows, 6> P = Eigen::Matrix<double, kInPlaneFullRows, 6>::Zero();
  P.block<1, 3>(0, 0) = target.d.transpose();
  P.block<1, 3>(1, 0) = b.transpose();
  if (target.mode == OrientationMode::kFull) {
    P.block<1, 3>(2, 3) = normal.transpose();
    P.block<1, 3>(3, 3) = target.R_DG.col(0).transpose();
  }
  if (target.mode == OrientationMode::kAxis) {
    // x_TCP·b from the rows x_TCP·h and x_TCP·w: b lies in span(h, w) (it is perpendicular to d).
    P(2, 3) = b.dot(target.h);
    P(2, 4) = b.dot(target.w);
  }
  // Plain loops: the fast path allocates nothing, and dynamic-size Eigen products may.
  for (int row = 0; row < rows; ++row) {
    g[row] = 0.0;
    for (int k = 0; k < full_rows; ++k) g[row] += P(row, k) * full[k];
  }
  if (J == nullptr) return;
  for (int c = 0; c <= n; ++c) {
    for (int row = 0; row < rows; ++row) {
      double v = 0.0;
      for (int k = 0; k < full_rows; ++k) v += P(row, k) * full_jacobian[c * full_rows + k];
      J[c * rows + row] = c == target.held_joint ? 0.0 : v;
    }
  }
}

}  // namespace

void docking_constraints(const KinematicChain& chain, const DockingTarget& target, const double* x,
                         double* g, double* J) {
  if (target.held_joint >= 0) return in_plane_constraints(chain, target, x, g, J);
  const int n = chain.dof();
  const int rows = constraint_rows(target.mode);
  const Evaluated e = evaluate(chain, target, x, g, J, rows);
  const Eigen::Matrix3d& X = e.pose.R_RT;
  const Eigen::Matrix3d& G = target.R_DG;
  if (target.mode == OrientationMode::kFull) {
    Eigen::Map<Eigen::Vector3d>{g + 3} =
        0.5 * (G.col(0).cross(X.col(0)) + G.col(1).cross(X.col(1)) + G.col(2).cross(X.col(2)));
    if (J != nullptr) {
      // d/dq_i ½ Σ g_k × (ω_i × x_k) = ½ (tr(Gᵀ X) I - X Gᵀ) ω_i
      const Eigen::Matrix3d M =
          0.5 * ((G.transpose() * X).trace() * Eigen::Matrix3d::Identity() - X * G.transpose());
      Eigen::Map<Eigen::MatrixXd>(J, rows, n + 1).block(3, 0, 3, n) = M * e.Jg.bottomRows<3>();
    }
    return;
  }
  const Eigen::Vector3d x0 = X.col(0);
  g[3] = x0.dot(target.h);
  g[4] = x0.dot(target.w);
  if (J != nullptr) {
    // d(x·h)/dq_i = h·(ω_i × x) = (x × h)·ω_i
    Eigen::Map<Eigen::MatrixXd> jac(J, rows, n + 1);
    jac.block(3, 0, 1, n) = x0.cross(target.h).transpose() * e.Jg.bottomRows<3>();
    jac.block(4, 0, 1, n) = x0.cross(target.w).transpose() * e.Jg.bottomRows<3>();
  }
}

double nearest_s(const KinematicChain& chain, const DockingTarget& target, const double* q) {
  return target.d.dot(chain.tip_pose(q).p_RT - target.p_DP);
}

double docking_error(const KinematicChain& chain, const DockingTarget& target, const double* q,
                     double* s) {
  const TipPose<double> pose = chain.tip_pose(q);
  *s = target.d.dot(pose.p_RT - target.p_DP);
  const double position = (pose.p_RT - target.p_DP - *s * target.d).norm();
  double angle = 0.0;
  if (target.mode == OrientationMode::kFull) {
    const Eigen::Matrix3d E = target.R_DG.transpose() * pose.R_RT;
    // atan2 form: accurate near zero, where acos((tr - 1) / 2) loses half the digits.
    const Eigen::Vector3d v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
    angle = std::atan2(0.5 * v.norm(), 0.5 * (E.trace() - 1.0));
  } else {
    const Eigen::Vector3d x0 = pose.R_RT.col(0);
    angle = std::atan2(x0.cross(-target.d).norm(), x0.dot(-target.d));
  }
  return std::hypot(position, angle);
}

}  // namespace dockplan::solver::internal
