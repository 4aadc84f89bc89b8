// The AUV state intake: every rejection with its code and a message naming the field and value.

#include "dockplan/planner/docking/vehicle_state.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace dockplan::planner::docking {
namespace {

VehicleStateSample good(double stamp = 1.0) {
  VehicleStateSample s;
  s.stamp_s = stamp;
  s.source = "usbl";
  s.p_DV = {1.0, 0.2, -0.1};
  s.v_DV_mps = {-0.5, 0.05, 0.0};
  for (int k = 0; k < 6; ++k) s.covariance[static_cast<std::size_t>(k * 7)] = 0.01;
  return s;
}

void expect_rejected(StateIntake& intake, VehicleStateSample s, IntakeCode code,
                     const std::string& message) {
  const std::uint64_t before = intake.rejected();
  const IntakeResult r = intake.check(&s);
  EXPECT_EQ(r.code, code) << r.message;
  EXPECT_EQ(r.message, message);
  EXPECT_EQ(intake.rejected(), before + 1);
}

TEST(StateIntake, AcceptsAGoodSampleAndRenormalisesANearlyUnitQuaternion) {
  StateIntake intake;
  VehicleStateSample s = good();
  s.q_DV.coeffs() *= 1.0005;
  const IntakeResult r = intake.check(&s);
  EXPECT_TRUE(r.accepted()) << r.message;
  EXPECT_NEAR(s.q_DV.norm(), 1.0, 1e-15);
  EXPECT_EQ(intake.accepted(), 1u);
  EXPECT_EQ(intake.rejected(), 0u);
}

TEST(StateIntake, RejectsNonFiniteFieldsByName) {
  StateIntake intake;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  VehicleStateSample s = good();
  s.stamp_s = nan;
  expect_rejected(intake, s, IntakeCode::kNonFinite, "stamp_s = nan: must be finite");
  s = good();
  s.p_DV.y() = nan;
  expect_rejected(intake, s, IntakeCode::kNonFinite, "p_DV.y = nan: must be finite");
  s = good();
  s.v_DV_mps.z() = std::numeric_limits<double>::infinity();
  expect_rejected(intake, s, IntakeCode::kNonFinite, "v_DV_mps.z = inf: must be finite");
  s = good();
  s.omega_rps.x() = nan;
  expect_rejected(intake, s, IntakeCode::kNonFinite, "omega_rps.x = nan: must be finite");
  s = good();
  s.q_DV.w() = nan;
  expect_rejected(intake, s, IntakeCode::kNonFinite, "q_DV.w = nan: must be finite");
  s = good();
  s.covariance[13] = nan;
  expect_rejected(intake, s, IntakeCode::kNonFinite, "covariance[13] = nan: must be finite");
}

TEST(StateIntake, RejectsAQuaternionFarFromUnit) {
  StateIntake intake;
  VehicleStateSample s = good();
  s.q_DV.coeffs() *= 1.2;
  expect_rejected(intake, s, IntakeCode::kBadQuaternion, "q_DV norm = 1.2: must be 1 within 0.001");
}

TEST(StateIntake, RejectsABadCovariance) {
  StateIntake intake;
  VehicleStateSample s = good();
  s.covariance[7] = -0.1;
  expect_rejected(intake, s, IntakeCode::kBadCovariance, "covariance[7] = -0.1: diagonal must be >= 0");
  s = good();
  s.covariance[1] = 0.2;
  s.covariance[6] = 0.1;
  expect_rejected(intake, s, IntakeCode::kBadCovariance,
                  "covariance[1] = 0.2 but covariance[6] = 0.1: must be symmetric");
}

TEST(StateIntake, RejectsATooFastVehicle) {
  IntakeOptions options;
  options.max_speed_mps = 2.0;
  StateIntake intake(options);
  VehicleStateSample s = good();
  s.v_DV_mps = {3.0, 0.0, 0.0};
  expect_rejected(intake, s, IntakeCode::kTooFast, "|v_DV_mps| = 3 m/s: above max_speed_mps = 2");
}

TEST(StateIntake, StampsMustIncreasePerSource) {
  StateIntake intake;
  VehicleStateSample s = good(2.0);
  ASSERT_TRUE(intake.check(&s).accepted());
  expect_rejected(intake, good(2.0), IntakeCode::kStampNotIncreasing,
                  "stamp_s = 2 from source 'usbl': not after its previous 2");
  expect_rejected(intake, good(1.5), IntakeCode::kStampNotIncreasing,
                  "stamp_s = 1.5 from source 'usbl': not after its previous 2");
  VehicleStateSample other = good(1.5);  // another source has its own order
  other.source = "dvl-ins";
  EXPECT_TRUE(intake.check(&other).accepted());
  // A rejected sample does not advance its source.
  VehicleStateSample later = good(2.5);
  EXPECT_TRUE(intake.check(&later).accepted());
}

TEST(StateIntake, LimitsTheNumberOfSources) {
  IntakeOptions options;
  options.max_sources = 2;
  StateIntake intake(options);
  for (const std::string name : {"usbl-a", "usbl-b"}) {
    VehicleStateSample s = good();
    s.source = name;
    ASSERT_TRUE(intake.check(&s).accepted());
  }
  VehicleStateSample c = good();
  c.source = std::string("usbl-c");
  expect_rejected(intake, c, IntakeCode::kTooManySources, "source = 'usbl-c': more than max_sources = 2 sources");
}

TEST(StateIntake, RejectsBadOptions) {
  IntakeOptions options;
  options.max_speed_mps = -1.0;
  EXPECT_THROW(StateIntake{options}, std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::planner::docking
