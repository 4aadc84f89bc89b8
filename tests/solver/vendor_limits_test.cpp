// Limits as vendors and MoveIt publish them: the limits file overrides the URDF, a limit is refused
// only when neither file gives it, ROS 2 parameter files are read, !degrees is honoured or refused.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

std::filesystem::path vendor_urdf() {
  return std::filesystem::path(DOCKPLAN_SOURCE_DIR) / "tests/data/vendor/vendor_6dof.urdf";
}

class VendorLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("dockplan_vendor_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // A prismatic rail and a continuous wrist, both with velocity="0" or no <limit>.
  std::filesystem::path rail_arm() const {
    return write("rail.urdf", R"(<robot name="rail">
  <link name="base"/><link name="carriage"/><link name="wrist"/><link name="tip"/>
  <joint name="rail" type="prismatic"><parent link="base"/><child link="carriage"/>
    <axis xyz="0 1 0"/><limit lower="-0.4" upper="0.4" velocity="0" effort="0"/></joint>
  <joint name="spin" type="continuous"><parent link="carriage"/><child link="wrist"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/></joint>
  <joint name="t" type="fixed"><parent link="wrist"/><child link="tip"/><origin xyz="0.1 0 0"/></joint>
</robot>)");
  }
  static std::string error_of(const std::filesystem::path& urdf, const ChainOptions& options = {}) {
    try {
      KinematicChain::FromUrdfFile(urdf, options);
    } catch (const ModelError& e) {
      return e.what();
    }
    return "no error";
  }
  std::filesystem::path dir_;
};

TEST_F(VendorLimits, PublishedVendorFileLoadsWithItsTip) {
  EXPECT_THAT(error_of(vendor_urdf()), AllOf(HasSubstr("several leaf links"), HasSubstr("--tip")));
  const KinematicChain chain = KinematicChain::FromUrdfFile(vendor_urdf(), {.root_link = {}, .tip_link = "tcp", .joint_limits_yaml = {}});
  ASSERT_EQ(chain.dof(), 6);
  EXPECT_EQ(chain.tip_link(), "tcp");
  // velocity="0" in the URDF, the ROS 2 parameter file's limits in force; j2's in degrees.
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.velocity, 1.0);
  EXPECT_NEAR(chain.joint(1).limits.velocity, 45.0 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(chain.joint(5).limits.velocity, 2.0);  // continuous, no <limit>
  EXPECT_TRUE(std::isinf(chain.joint(5).limits.upper));
  EXPECT_DOUBLE_EQ(chain.joint(2).limits.acceleration, 2.5);
  EXPECT_TRUE(chain.has_acceleration_limits());
  EXPECT_EQ(chain.limits_file().filename(), "vendor_6dof.joint_limits.yaml");
  // A root inside the URDF is honoured too.
  const KinematicChain from_base = KinematicChain::FromUrdfFile(vendor_urdf(), {.root_link = "arm_base", .tip_link = "tcp", .joint_limits_yaml = {}});
  EXPECT_EQ(from_base.root_link(), "arm_base");
  EXPECT_EQ(from_base.dof(), 6);
}

TEST_F(VendorLimits, LimitsFileOverridesTheUrdfAndRefusesOnlyWhenNeitherGivesOne) {
  const std::filesystem::path urdf = rail_arm();
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("joint 'rail'"), HasSubstr("no velocity limit"),
                                    HasSubstr("velocity=\"0.000000\""), HasSubstr("no rail.joint_limits.yaml")));
  write("rail.joint_limits.yaml", R"(joint_limits:
  rail: {has_velocity_limits: true, max_velocity: 0.2, has_position_limits: true, min_position: -0.3, max_position: 0.35}
)");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("joint 'spin'"), HasSubstr("no <limit> element"),
                                    HasSubstr("rail.joint_limits.yaml")));
  write("rail.joint_limits.yaml", R"(joint_limits:
  rail: {has_velocity_limits: true, max_velocity: 0.2, has_position_limits: true, min_position: -0.3, max_position: 0.35}
  spin: {has_velocity_limits: true, max_velocity: !degrees 90, has_acceleration_limits: true, max_acceleration: !degrees 180}
)");
  const KinematicChain chain = KinematicChain::FromUrdfFile(urdf);
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.velocity, 0.2);
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.lower, -0.3);
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.upper, 0.35);
  EXPECT_NEAR(chain.joint(1).limits.velocity, 0.5 * std::numbers::pi, 1e-15);
  EXPECT_NEAR(chain.joint(1).limits.acceleration, std::numbers::pi, 1e-15);
  // The rail has no acceleration limit: loading works, motion says what is missing.
  EXPECT_FALSE(chain.has_acceleration_limits());
  EXPECT_TRUE(std::isnan(chain.joint(0).limits.acceleration));
  try {
    (void)MotionLimits::FromChain(chain);
    ADD_FAILURE() << "motion accepted a chain without acceleration limits";
  } catch (const ModelError& e) {
    EXPECT_THAT(std::string(e.what()), AllOf(HasSubstr("joint 'rail'"), HasSubstr("acceleration"),
                                             HasSubstr("rail.joint_limits.yaml")));
  }
}

TEST_F(VendorLimits, DegreesOnAPrismaticJointAndUnknownTagsAreRefused) {
  const std::filesystem::path urdf = rail_arm();
  write("rail.joint_limits.yaml", R"(joint_limits:
  rail: {has_velocity_limits: true, max_velocity: !degrees 10}
  spin: {has_velocity_limits: true, max_velocity: 1}
)");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("joint_limits.rail.max_velocity"), HasSubstr("!degrees"),
                                    HasSubstr("prismatic")));
  write("rail.joint_limits.yaml", R"(joint_limits:
  rail: {has_velocity_limits: true, max_velocity: 0.1}
  spin: {has_velocity_limits: true, max_velocity: !deg 60}
)");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("joint_limits.spin.max_velocity"), HasSubstr("'!deg'")));
}

TEST_F(VendorLimits, MoveItSetupAssistantFlagsAndRos2Nesting) {
  const std::filesystem::path urdf = rail_arm();
  // has_*_limits false: the value is ignored, whatever it is (MoveIt), and the URDF's stays.
  write("rail.joint_limits.yaml", R"(default_velocity_scaling_factor: 0.1
joint_limits:
  rail: {has_velocity_limits: true, max_velocity: 0.25, has_acceleration_limits: false, max_acceleration: 0}
  spin: {has_velocity_limits: true, max_velocity: 1.5, has_acceleration_limits: true, max_acceleration: 3}
)");
  KinematicChain chain = KinematicChain::FromUrdfFile(urdf);
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.velocity, 0.25);
  EXPECT_TRUE(std::isnan(chain.joint(0).limits.acceleration));
  // A node name instead of /**, and the parts joined with dots as ROS 2 allows.
  write("rail.joint_limits.yaml", R"(move_group:
  ros__parameters:
    robot_description_planning.joint_limits:
      rail: {has_velocity_limits: true, max_velocity: 0.3, has_acceleration_limits: true, max_acceleration: 0.5}
      spin: {has_velocity_limits: true, max_velocity: 1.5, has_acceleration_limits: true, max_acceleration: 3}
)");
  chain = KinematicChain::FromUrdfFile(urdf);
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.velocity, 0.3);
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.acceleration, 0.5);
  write("rail.joint_limits.yaml", "robot_description_planning:\n  cartesian_limits: {max_trans_vel: 1}\n");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("rail.joint_limits.yaml"), HasSubstr("no 'joint_limits:' map")));
  write("rail.joint_limits.yaml", "joint_limits:\n  rail: {has_velocity_limits: yes please, max_velocity: 1}\n");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("joint_limits.rail.has_velocity_limits"), HasSubstr("yes please")));
}

TEST_F(VendorLimits, ModelWithoutLimitsFileLoads) {
  const std::filesystem::path urdf = write("bare.urdf", R"(<robot name="bare">
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="0.7" effort="1"/></joint>
</robot>)");
  const KinematicChain chain = KinematicChain::FromUrdfFile(urdf);
  EXPECT_DOUBLE_EQ(chain.joint(0).limits.velocity, 0.7);
  EXPECT_TRUE(chain.limits_file().empty());
  EXPECT_FALSE(chain.has_acceleration_limits());
  try {
    chain.require_acceleration_limits("motion");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_THAT(std::string(e.what()), AllOf(HasSubstr("joint 'j'"), HasSubstr("motion"), HasSubstr("none was found")));
  }
}

}  // namespace
}  // namespace dockplan::solver
