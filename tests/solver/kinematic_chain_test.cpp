// Forward kinematics and the geometric Jacobian of the reference arm, against hand-computed poses,
// central finite differences and Ceres Jets.

#include <cmath>
#include <numbers>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/kinematics/reach.hpp"
#include "reference_arm.hpp"

namespace dockplan::solver {
namespace {

using dockplan::testing::random_config;
using dockplan::testing::reference_chain;
constexpr double kPi = std::numbers::pi;

JointVector config(double slew, double shoulder, double elbow, double wrist_yaw, double wrist_roll) {
  JointVector q(5);
  q << slew, shoulder, elbow, wrist_yaw, wrist_roll;
  return q;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

void expect_pose(const JointVector& q, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  const Eigen::Isometry3d X = reference_chain().X_RT(q);
  EXPECT_TRUE(X.translation().isApprox(p, 1e-12) || (X.translation() - p).norm() < 1e-12)
      << "p = " << X.translation().transpose() << ", expected " << p.transpose();
  EXPECT_LT((X.linear() - R).norm(), 1e-12) << "R =\n" << X.linear();
}

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

TEST(ReferenceArm, HasTheFiveJointsOfTheSpecification) {
  const KinematicChain& chain = reference_chain();
  ASSERT_EQ(chain.dof(), 5);
  EXPECT_EQ(chain.root_link(), "ds_body");
  EXPECT_EQ(chain.tip_link(), "tcp");
  const char* names[] = {"slew", "shoulder", "elbow", "wrist_yaw", "wrist_roll"};
  const double upper[] = {2.618, 1.745, 2.618, 2.094, 2.967};
  const double velocity[] = {0.8, 0.6, 0.8, 1.0, 1.2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(chain.joint(i).name, names[i]);
    EXPECT_DOUBLE_EQ(chain.joint(i).limits.upper, upper[i]);
    EXPECT_DOUBLE_EQ(chain.joint(i).limits.lower, -upper[i]);
    EXPECT_DOUBLE_EQ(chain.joint(i).limits.velocity, velocity[i]);
    EXPECT_DOUBLE_EQ(chain.joint(i).limits.acceleration, 2.0);
  }
  EXPECT_TRUE(chain.X_R_fixed("base_link").translation().isApprox(Eigen::Vector3d(0.15, 0, 0)));
  EXPECT_THROW(chain.X_R_fixed("forearm"), std::invalid_argument);
}

TEST(ForwardKinematics, MatchesHandComputedPoses) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Stretched out along +x at shoulder height: 0.15 + 0.45 + 0.40 + 0.15.
  expect_pose(config(0, 0, 0, 0, 0), {1.15, 0, 0.10}, I);
  // Slewed to +y about the base axis at x = 0.15.
  expect_pose(config(kPi / 2, 0, 0, 0, 0), {0.15, 1.0, 0.10}, Rz(kPi / 2));
  // Shoulder +90° about y points the whole arm down.
  expect_pose(config(0, kPi / 2, 0, 0, 0), {0.15, 0, 0.10 - 1.0}, Ry(kPi / 2));
  // Elbow -90° points forearm and gripper up from x = 0.60.
  expect_pose(config(0, 0, -kPi / 2, 0, 0), {0.60, 0, 0.10 + 0.55}, Ry(-kPi / 2));
  // Wrist yaw +90° turns the gripper to +y at the wrist (x = 1.0).
  expect_pose(config(0, 0, 0, kPi / 2, 0), {1.0, 0.15, 0.10}, Rz(kPi / 2));
  // Wrist roll spins the TCP frame about its own x axis, in place.
  expect_pose(config(0, 0, 0, 0, 0.7), {1.15, 0, 0.10}, Rx(0.7));
  // Slewed to -x, elbow +90° drops the forearm straight down from (-0.30, 0, 0.10) to the wrist
  // at (-0.30, 0, -0.30); wrist yaw +90° then points the gripper along -y.
  expect_pose(config(kPi, 0, kPi / 2, kPi / 2, 0), {-0.30, -0.15, -0.30},
              Rz(kPi) * Ry(kPi / 2) * Rz(kPi / 2));
}

TEST(Jacobian, MatchesCentralFiniteDifferencesAtRandomConfigurations) {
  const KinematicChain& chain = reference_chain();
  std::mt19937_64 rng(7);
  const double h = 1e-6;
  double worst = 0.0;
  for (int sample = 0; sample < 1000; ++sample) {
    const JointVector q = random_config(rng);
    const Jacobian J = chain.jacobian(q);
    ASSERT_EQ(J.cols(), 5);
    for (int i = 0; i < chain.dof(); ++i) {
      JointVector plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const Eigen::Isometry3d Xp = chain.X_RT(plus), Xm = chain.X_RT(minus);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::Matrix3d dR = (Xp.linear() - Xm.linear()) / (2 * h);
      const Eigen::Vector3d w = vee(dR * chain.X_RT(q).linear().transpose());
      worst = std::max(worst, (J.col(i).head<3>() - v).cwiseAbs().maxCoeff());
      worst = std::max(worst, (J.col(i).tail<3>() - w).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(ForwardKinematics, CeresJetsAgreeWithTheAnalyticJacobian) {
  const KinematicChain& chain = reference_chain();
  using Jet = ceres::Jet<double, 5>;
  std::mt19937_64 rng(11);
  for (int sample = 0; sample < 200; ++sample) {
    const JointVector q = random_config(rng);
    Jet qj[5];
    for (int i = 0; i < 5; ++i) qj[i] = Jet(q[i], i);
    const TipPose<Jet> pose = chain.tip_pose(qj);
    const Jacobian J = chain.jacobian(q);
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = pose.R_RT(r, c).a;
    }
    for (int i = 0; i < 5; ++i) {
      Eigen::Vector3d v;
      Eigen::Matrix3d dR;
      for (int r = 0; r < 3; ++r) {
        v[r] = pose.p_RT[r].v[i];
        for (int c = 0; c < 3; ++c) dR(r, c) = pose.R_RT(r, c).v[i];
      }
      EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-12);
      EXPECT_LT((J.col(i).tail<3>() - vee(dR * R.transpose())).norm(), 1e-12);
    }
  }
}

TEST(ForwardKinematics, WrongJointCountIsAClearError) {
  const JointVector q = JointVector::Zero(4);
  try {
    reference_chain().X_RT(q);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4 entries"), std::string::npos) << e.what();
  }
}

TEST(JointFrames, ComposeToTheTipPose) {
  const KinematicChain& chain = reference_chain();
  std::mt19937_64 rng(3);
  Eigen::Isometry3d X_RJ[kMaxDof];
  for (int sample = 0; sample < 50; ++sample) {
    const JointVector q = random_config(rng);
    chain.joint_frames(q.data(), X_RJ);
    const ChainLink* tcp = chain.find_link("tcp");
    ASSERT_NE(tcp, nullptr);
    EXPECT_LT(((X_RJ[tcp->joint] * tcp->X_JL).matrix() - chain.X_RT(q).matrix()).norm(), 1e-12);
  }
}

TEST(Reach, OfTheReferenceArmIsItsStretchedLength) {
  // Shoulder on the slew axis, then 0.45 + 0.40 + 0.15 m stretched horizontally.
  EXPECT_NEAR(reach(reference_chain()), 1.0, 1e-6);
}

}  // namespace
}  // namespace dockplan::solver
