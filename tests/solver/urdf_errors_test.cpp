// Every way a model file can be unusable gets a one-line error naming the file and the element.

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"
#include "reference_arm.hpp"

namespace dockplan::solver {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

class UrdfErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("dockplan_urdf_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  // A two-joint arm; `joint2` replaces the second joint's body.
  std::filesystem::path arm(const std::string& joint2 =
                                R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)",
                            bool with_limits_file = true) const {
    if (with_limits_file) {
      write("arm.joint_limits.yaml", R"(joint_limits:
  j1: {has_acceleration_limits: true, max_acceleration: 2.0}
  j2: {has_acceleration_limits: true, max_acceleration: 2.0}
)");
    }
    return write("arm.urdf", R"(<robot name="arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0"/>)" + joint2 + R"(</joint>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.2 0 0"/></joint>
</robot>)");
  }

  static std::string error_of(const std::filesystem::path& urdf, const ChainOptions& options = {}) {
    try {
      KinematicChain::FromUrdfFile(urdf, options);
    } catch (const ModelError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
      return what;
    }
    ADD_FAILURE() << "no ModelError for " << urdf;
    return "";
  }

  std::filesystem::path dir_;
};

TEST_F(UrdfErrors, TheValidArmLoads) {
  const KinematicChain chain = KinematicChain::FromUrdfFile(arm());
  EXPECT_EQ(chain.dof(), 2);
  EXPECT_EQ(chain.tip_link(), "tip");
  EXPECT_TRUE(chain.X_RT(JointVector::Zero(2)).translation().isApprox(Eigen::Vector3d(0.7, 0, 0)));
}

TEST_F(UrdfErrors, MissingFile) {
  EXPECT_THAT(error_of(dir_ / "nope.urdf"), AllOf(HasSubstr("nope.urdf"), HasSubstr("no such file")));
}

TEST_F(UrdfErrors, MalformedXml) {
  EXPECT_THAT(error_of(write("bad.urdf", "<robot name='x'><link name='a'>")),
              AllOf(HasSubstr("bad.urdf"), HasSubstr("malformed URDF")));
}

TEST_F(UrdfErrors, UnknownRootAndTip) {
  EXPECT_THAT(error_of(arm(), {.root_link = "nowhere", .tip_link = "", .joint_limits_yaml = {}}),
              HasSubstr("unknown root link 'nowhere'"));
  EXPECT_THAT(error_of(arm(), {.root_link = "", .tip_link = "hand", .joint_limits_yaml = {}}),
              HasSubstr("unknown tip link 'hand'"));
}

TEST_F(UrdfErrors, TipNotBelowRoot) {
  EXPECT_THAT(error_of(arm(), {.root_link = "l2", .tip_link = "l1", .joint_limits_yaml = {}}),
              HasSubstr("tip link 'l1' is not below root link 'l2'"));
}

TEST_F(UrdfErrors, MissingLimits) {
  // urdfdom itself refuses a revolute joint without <limit>; its reason is in our one line.
  EXPECT_THAT(error_of(arm(R"(<axis xyz="0 1 0"/>)")),
              AllOf(HasSubstr("arm.urdf"), HasSubstr("malformed URDF"), HasSubstr("j2")));
  // A continuous joint may omit <limit> in URDF, but we need its velocity limit.
  const std::filesystem::path continuous = write("c.urdf", R"(<robot name="c">
  <link name="a"/><link name="b"/>
  <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/></joint>
</robot>)");
  write("c.joint_limits.yaml", "joint_limits:\n  spin: {has_acceleration_limits: true, max_acceleration: 1}\n");
  EXPECT_THAT(error_of(continuous), AllOf(HasSubstr("joint 'spin'"), HasSubstr("no <limit>")));
  // Position limits missing on a revolute joint read as lower = upper = 0.
  EXPECT_THAT(error_of(arm(R"(<axis xyz="0 1 0"/><limit velocity="1" effort="1"/>)")),
              AllOf(HasSubstr("joint 'j2'"), HasSubstr("missing position limits")));
}

TEST_F(UrdfErrors, MissingAccelerationLimits) {
  EXPECT_THAT(error_of(arm(R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)", false)),
              HasSubstr("no acceleration limits"));
  write("arm.joint_limits.yaml", "joint_limits:\n  j1: {has_acceleration_limits: true, max_acceleration: 2}\n");
  const std::filesystem::path urdf = dir_ / "arm.urdf";
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("arm.joint_limits.yaml"), HasSubstr("joint_limits.j2")));
  write("arm.joint_limits.yaml", "joint_limits:\n  j1: {has_acceleration_limits: true, max_acceleration: -2}\n");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("joint_limits.j1.max_acceleration"), HasSubstr("> 0")));
  write("arm.joint_limits.yaml", "joint_limits: [1, 2\n");
  EXPECT_THAT(error_of(urdf), HasSubstr("malformed YAML"));
}

// yaml-cpp throws its own exceptions when a document is subscripted in the wrong shape; the
// limits file answers with a ModelError naming itself instead (found by the fuzz target).
TEST_F(UrdfErrors, LimitsFilesOfTheWrongShapeAreModelErrors) {
  arm();
  const std::filesystem::path urdf = dir_ / "arm.urdf";
  write("arm.joint_limits.yaml", "just a scalar\n");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("arm.joint_limits.yaml"), HasSubstr("no 'joint_limits:' map")));
  write("arm.joint_limits.yaml", "- a\n- list\n");
  EXPECT_THAT(error_of(urdf), HasSubstr("no 'joint_limits:' map"));
  write("arm.joint_limits.yaml", "joint_limits:\n  ? [j1, j2]\n  : {has_acceleration_limits: true, max_acceleration: 2}\n");
  EXPECT_THAT(error_of(urdf), HasSubstr("joint_limits: a key at line 2 is not a joint name"));
}

TEST_F(UrdfErrors, ZeroAxis) {
  EXPECT_THAT(error_of(arm(R"(<axis xyz="0 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>)")),
              AllOf(HasSubstr("arm.urdf"), HasSubstr("joint 'j2'"), HasSubstr("is zero")));
}

TEST_F(UrdfErrors, ZeroVelocityLimit) {
  EXPECT_THAT(error_of(arm(R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="0" effort="1"/>)")),
              AllOf(HasSubstr("joint 'j2'"), HasSubstr("velocity")));
}

TEST_F(UrdfErrors, UnsupportedJointType) {
  const std::filesystem::path urdf = write("f.urdf", R"(<robot name="f">
  <link name="a"/><link name="b"/>
  <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint>
</robot>)");
  write("f.joint_limits.yaml", "joint_limits: {}\n");
  EXPECT_THAT(error_of(urdf), AllOf(HasSubstr("joint 'free'"), HasSubstr("unsupported")));
}

TEST_F(UrdfErrors, SeveralLeavesNeedATip) {
  const std::filesystem::path urdf = write("y.urdf", R"(<robot name="y">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="jc" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)");
  write("y.joint_limits.yaml", "joint_limits:\n  jb: {has_acceleration_limits: true, max_acceleration: 1}\n  jc: {has_acceleration_limits: true, max_acceleration: 1}\n");
  EXPECT_THAT(error_of(urdf), HasSubstr("several leaf links"));
  EXPECT_EQ(KinematicChain::FromUrdfFile(urdf, {.root_link = "", .tip_link = "c", .joint_limits_yaml = {}}).dof(), 1);
}

}  // namespace
}  // namespace dockplan::solver
