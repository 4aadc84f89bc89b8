// Travel direction, projection-plane basis and grasp frame, against docs/design.md's conventions.

#include <cmath>
#include <random>
#include <limits>
#include <numbers>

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

TEST(GraspAttitude, InvertsTheGraspFrameOverRandomDirectionsAndRolls) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> heading(-std::numbers::pi + 1e-3, std::numbers::pi);
  std::uniform_real_distribution<double> pitch(-1.5, 1.5);
  std::uniform_real_distribution<double> roll(-std::numbers::pi + 1e-3, std::numbers::pi);
  for (int k = 0; k < 500; ++k) {
    const ApproachDirection direction(heading(rng), pitch(rng));
    const double phi = roll(rng);
    const GraspAttitude attitude = attitude_of_grasp(direction.R_DG(phi));
    EXPECT_NEAR(attitude.direction.heading(), direction.heading(), 1e-9) << k;
    EXPECT_NEAR(attitude.direction.pitch(), direction.pitch(), 1e-9) << k;
    EXPECT_NEAR(attitude.roll_rad, phi, 1e-9) << k;
    // path_of_grasp is the same inversion plus the offsets.
    const Eigen::Vector3d p_DR(0.15, -0.2, 0.05);
    const ApproachPath path(direction, 0.3, -0.1, p_DR);
    const GraspedPath g = path_of_grasp(direction.R_DG(phi), path.point(0.7), p_DR);
    EXPECT_NEAR(g.roll_rad, phi, 1e-9) << k;
    EXPECT_NEAR(g.u_m, 0.3, 1e-12) << k;
    EXPECT_NEAR(g.v_m, -0.1, 1e-12) << k;
    EXPECT_NEAR(g.s_m, 0.7, 1e-12) << k;
  }
}

TEST(GraspAttitude, AVerticalTravelDirectionIsRefusedNamingPitch) {
  // A grasp frame whose gripper x points straight up: the vehicle would travel straight down.
  const Eigen::Matrix3d R_DG =
      Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  try {
    attitude_of_grasp(R_DG);
    FAIL() << "a vertical travel direction was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("pitch"));
  }
}

}  // namespace
}  // namespace dockplan::solver
