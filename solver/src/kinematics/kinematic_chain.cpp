#include "dockplan/solver/kinematics/kinematic_chain.hpp"

#include "dockplan/solver/kinematics/model_error.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace dockplan::solver {
namespace {

bool is_identity_rotation(const Eigen::Isometry3d& X) {
  return X.linear().isIdentity(0.0);
}

void validate_joint(const Joint& j) {
  const auto bad = [&j](const std::string& what) {
    throw std::invalid_argument("joint '" + j.name + "': " + what);
  };
  if (std::abs(j.axis.norm() - 1.0) > 1e-12) bad("axis is not a unit vector");
  if (!j.X_PJ.matrix().allFinite()) bad("origin is not finite");
  const JointLimits& l = j.limits;
  if (std::isnan(l.lower) || std::isnan(l.upper) || l.lower > l.upper) {
    bad("position limits [" + std::to_string(l.lower) + ", " + std::to_string(l.upper) +
        "] are not an interval");
  }
  if (j.type != JointType::kContinuous && !(std::isfinite(l.lower) && std::isfinite(l.upper))) {
    bad("position limits must be finite for a " + std::string(to_string(j.type)) + " joint");
  }
  if (!std::isfinite(l.velocity) || l.velocity <= 0.0) {
    bad("velocity limit must be finite and > 0, got " + std::to_string(l.velocity));
  }
  if (!std::isnan(l.acceleration) && (!std::isfinite(l.acceleration) || l.acceleration <= 0.0)) {
    bad("acceleration limit must be finite and > 0 (or NaN: not given), got " + std::to_string(l.acceleration));
  }
}

}  // namespace

KinematicChain::KinematicChain(std::string model_name, std::string root_link,
                               std::string tip_link, std::vector<Joint> joints,
                               const Eigen::Isometry3d& X_LT, std::vector<ChainLink> links,
                               std::filesystem::path limits_file)
    : model_name_(std::move(model_name)),
      root_link_(std::move(root_link)),
      tip_link_(std::move(tip_link)),
      limits_file_(std::move(limits_file)),
      joints_(std::move(joints)),
      X_LT_(X_LT),
      links_(std::move(links)) {
  if (joints_.empty()) throw std::invalid_argument("chain has no movable joint");
  if (joints_.size() > static_cast<std::size_t>(kMaxDof)) {
    throw std::invalid_argument("chain has " + std::to_string(joints_.size()) +
                                " movable joints, at most " + std::to_string(kMaxDof));
  }
  for (const Joint& j : joints_) {
    validate_joint(j);
    Segment g;
    g.R_PJ = j.X_PJ.linear();
    g.p_PJ = j.X_PJ.translation();
    g.axis = j.axis;
    g.rotates = !is_identity_rotation(j.X_PJ);
    g.prismatic = j.is_prismatic();
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(j.axis[k]) - 1.0) == 0.0) {
        g.principal = k;
        g.sign = j.axis[k] > 0 ? 1.0 : -1.0;
      }
    }
    segments_.push_back(g);
  }
  if (!X_LT_.matrix().allFinite()) throw std::invalid_argument("tip transform is not finite");
  tip_rotates_ = !is_identity_rotation(X_LT_);
  for (const ChainLink& link : links_) {
    if (link.joint < -1 || link.joint >= dof()) {
      throw std::invalid_argument("link '" + link.name + "' rides on joint " +
                                  std::to_string(link.joint) + ", outside the chain");
    }
  }
}

bool KinematicChain::has_acceleration_limits() const {
  for (const Joint& j : joints_) {
    if (std::isnan(j.limits.acceleration)) return false;
  }
  return true;
}

void KinematicChain::require_acceleration_limits(const std::string& needed_for) const {
  for (const Joint& j : joints_) {
    if (!std::isnan(j.limits.acceleration)) continue;
    const std::string where = limits_file_.empty() ? "a joint_limits.yaml beside the URDF (none was found)"
                                                   : limits_file_.string();
    throw ModelError("joint '" + j.name + "' has no acceleration limit, which " + needed_for +
                     " needs: give has_acceleration_limits: true and max_acceleration in " + where);
  }
}

std::vector<std::string> KinematicChain::fixed_links() const {
  std::vector<std::string> names;
  for (const ChainLink& link : links_) {
    if (link.joint < 0) names.push_back(link.name);
  }
  return names;
}

const ChainLink* KinematicChain::find_link(const std::string& name) const {
  for (const ChainLink& link : links_) {
    if (link.name == name) return &link;
  }
  return nullptr;
}

Eigen::Isometry3d KinematicChain::X_R_fixed(const std::string& name) const {
  const ChainLink* link = find_link(name);
  if (link == nullptr) {
    std::string fixed;
    for (const std::string& l : fixed_links()) fixed += (fixed.empty() ? "" : ", ") + l;
    throw std::invalid_argument("link '" + name + "' is not on the chain " + root_link_ + " -> " + tip_link_ +
                                " (links fixed to its root: " + fixed + ")");
  }
  if (link->joint != -1) {
    throw std::invalid_argument("link '" + name + "' moves with joint '" +
                                joint(link->joint).name + "', it is not fixed to the root");
  }
  return link->X_JL;
}

void KinematicChain::joint_frames(const double* q, Eigen::Isometry3d* X_RJ) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    X = X * j.X_PJ;
    if (j.is_prismatic()) {
      X.translation() += X.linear() * (j.axis * q[i]);
    } else {
      Eigen::Matrix3d R = X.linear();
      rotate(segments_[i], q[i], &R);
      X.linear() = R;
    }
    X_RJ[i] = X;
  }
}

namespace {
template <typename Field>
JointVector collect(const std::vector<Joint>& joints, Field field) {
  JointVector v(static_cast<Eigen::Index>(joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i) v[static_cast<Eigen::Index>(i)] = field(joints[i]);
  return v;
}
}  // namespace

JointVector KinematicChain::lower_limits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.lower; });
}
JointVector KinematicChain::upper_limits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.upper; });
}
JointVector KinematicChain::velocity_limits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.velocity; });
}
JointVector KinematicChain::acceleration_limits() const {
  return collect(joints_, [](const Joint& j) { return j.limits.acceleration; });
}

bool KinematicChain::within_limits(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  check_size(q);
  for (int i = 0; i < dof(); ++i) {
    if (!joint(i).within_position_limits(q[i])) return false;
  }
  return true;
}

void KinematicChain::check_size(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != dof()) {
    throw std::invalid_argument("joint vector has " + std::to_string(q.size()) +
                                " entries, the chain has " + std::to_string(dof()) + " joints");
  }
}

Eigen::Isometry3d KinematicChain::X_RT(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  check_size(q);
  const TipPose<double> pose = tip_pose(q.data());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = pose.R_RT;
  X.translation() = pose.p_RT;
  return X;
}

void KinematicChain::rotate(const Segment& g, double angle, Eigen::Matrix3d* R) {
  if (g.principal >= 0) {
    internal::rotate_about_principal(*R, g.principal, std::cos(g.sign * angle),
                                     std::sin(g.sign * angle));
  } else {
    *R = *R * internal::axis_rotation(g.axis, angle);
  }
}

void KinematicChain::jacobian(const double* q, Jacobian* J) const {
  TipPose<double> pose;
  pose_and_jacobian(q, &pose, J);
}

void KinematicChain::pose_and_jacobian(const double* q, TipPose<double>* pose, Jacobian* J) const {
  // Same walk as tip_pose(), remembering each joint's axis and origin in the root frame.
  Eigen::Matrix<double, 3, kMaxDof> axes;
  Eigen::Matrix<double, 3, kMaxDof> origins;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    p += R * j.X_PJ.translation();
    if (segments_[i].rotates) R = R * j.X_PJ.linear();
    const Eigen::Index c = static_cast<Eigen::Index>(i);
    axes.col(c) = R * j.axis;
    origins.col(c) = p;
    if (j.is_prismatic()) {
      p += axes.col(c) * q[i];
    } else {
      rotate(segments_[i], q[i], &R);
    }
  }
  p += R * X_LT_.translation();
  if (tip_rotates_) R = R * X_LT_.linear();
  pose->R_RT = R;
  pose->p_RT = p;
  J->resize(6, dof());
  for (Eigen::Index c = 0; c < dof(); ++c) {
    if (joints_[static_cast<std::size_t>(c)].is_prismatic()) {
      J->col(c).head<3>() = axes.col(c);
      J->col(c).tail<3>().setZero();
    } else {
      J->col(c).head<3>() = axes.col(c).cross(p - origins.col(c));
      J->col(c).tail<3>() = axes.col(c);
    }
  }
}

Jacobian KinematicChain::jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  check_size(q);
  Jacobian J;
  jacobian(q.data(), &J);
  return J;
}

}  // namespace dockplan::solver
