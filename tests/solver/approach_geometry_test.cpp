// Travel direction, projection-plane basis and grasp frame, against docs/design.md's conventions.

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "reference_arm.hpp"

namespace dockplan::solver {
namespace {

using ::testing::HasSubstr;

TEST(ApproachDirection, HeadOnVehicleComesAlongMinusX) {
  const ApproachDirection direction = ApproachDirection::FromDegrees(180, 0);
  EXPECT_LT((direction.d() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((direction.h() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);  // vehicle's left
  EXPECT_LT((direction.w() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  // The gripper faces the oncoming vehicle: the grasp frame of a head-on vehicle is the DS frame.
  EXPECT_LT((direction.R_DG() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(ApproachDirection, BasisIsRightHandedAndOrthonormalForAscendingPaths) {
  const ApproachDirection direction = ApproachDirection::FromDegrees(210, 15);
  EXPECT_NEAR(direction.d().z(), std::sin(15 * M_PI / 180), 1e-15);
  EXPECT_NEAR(direction.h().z(), 0.0, 1e-15);
  Eigen::Matrix3d B;
  B << direction.d(), direction.h(), direction.w();
  EXPECT_LT((B.transpose() * B - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(B.determinant(), 1.0, 1e-14);
  EXPECT_LT((direction.R_DB() - B).norm(), 1e-15);
}

TEST(ApproachDirection, RollTurnsTheBodyAboutTravel) {
  const ApproachDirection direction = ApproachDirection::FromDegrees(180, 0);
  const Eigen::Matrix3d R = direction.R_DB(M_PI / 2);
  EXPECT_LT((R.col(0) - direction.d()).norm(), 1e-15);
  EXPECT_LT((R.col(1) - direction.w()).norm(), 1e-15);  // left side rolled up
}

TEST(ApproachDirection, BadAnglesNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto error = [](auto make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error([] { ApproachDirection::FromDegrees(180, 90); }), HasSubstr("pitch_deg = 90"));
  EXPECT_THAT(error([] { ApproachDirection::FromDegrees(180, -90); }), HasSubstr("pitch_deg = -90"));
  EXPECT_THAT(error([nan] { ApproachDirection::FromDegrees(nan, 0); }), HasSubstr("heading_deg = nan"));
  EXPECT_THAT(error([] { ApproachDirection::FromDegrees(400, 0); }), HasSubstr("heading_deg = 400"));
  EXPECT_THAT(error([] { ApproachDirection(0, M_PI / 2); }), HasSubstr("pitch ="));
  const ApproachDirection ok = ApproachDirection::FromDegrees(180, 0);
  EXPECT_THAT(error([&] { ApproachPath(ok, nan, 0, Eigen::Vector3d::Zero()); }), HasSubstr("u = nan"));
  EXPECT_THAT(error([&] { ApproachPath(ok, 0, nan, Eigen::Vector3d::Zero()); }), HasSubstr("v = nan"));
  EXPECT_THAT(error([&] { ok.R_DB(nan); }), HasSubstr("roll = nan"));
}

TEST(ApproachPath, TheStretchedArmGraspsTheCentralPathRaisedByTenCentimetres) {
  const KinematicChain& chain = dockplan::testing::reference_chain();
  const ApproachDirection direction = ApproachDirection::FromDegrees(180, 0);
  const ApproachPath path(direction, 0.0, 0.10, chain.X_R_fixed("base_link").translation());
  const Eigen::Isometry3d X = chain.X_RT(JointVector::Zero(5));
  // TCP at (1.15, 0, 0.10) = reference (0.15, 0, 0) + 0.10 w + s d with s = -1.
  EXPECT_LT((path.point(-1.0) - X.translation()).norm(), 1e-15);
  EXPECT_LT((direction.R_DG() - X.linear()).norm(), 1e-15);
}

}  // namespace
}  // namespace dockplan::solver
