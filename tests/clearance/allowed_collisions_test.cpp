// The allowed-collision list (SRDF) and the model files' error messages.

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clearance_fixture.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"

namespace dockplan::solver {
namespace {

using testing::read_text;
using testing::reference_chain;
using testing::reference_clearance;
using testing::scratch_model_dir;
using testing::write_text;

bool checks(const ClearanceModel& m, const std::string& x, const std::string& y) {
  return std::any_of(m.pairs().begin(), m.pairs().end(), [&](const CheckedPair& p) {
    return (p.link_a == x && p.link_b == y) || (p.link_a == y && p.link_b == x);
  });
}

// The ModelError message of loading urdf with srdf, or "" when it loads.
std::string load_error(const std::filesystem::path& urdf, const std::filesystem::path& srdf = {}) {
  try {
    ClearanceModel::Load(KinematicChain::FromUrdfFile(urdf), urdf, srdf);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

std::string srdf_with(const std::string& body, const std::string& robot = "reference_5dof") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"" + robot + "\">\n" + body + "\n</robot>\n";
}

TEST(AllowedCollisions, ShippedSrdfExemptsTheLinksTouchingTheDs) {
  const ClearanceModel& m = reference_clearance();
  EXPECT_EQ(m.srdf_path(), testing::model_dir() / "reference_5dof.srdf");
  for (const char* link : {"base_link", "slew_link", "upper_arm"}) {
    const auto& allowed = m.allowed_collisions();
    const auto it = std::find_if(allowed.begin(), allowed.end(), [&](const AllowedCollision& a) {
      return (a.link1 == link && a.link2 == "ds_body") || (a.link2 == link && a.link1 == "ds_body");
    });
    ASSERT_NE(it, allowed.end()) << link;
    EXPECT_FALSE(it->reason.empty()) << link;
    EXPECT_FALSE(checks(m, link, "ds_body")) << link;
  }
  // At q = 0 the slew housing reaches 0.05 m into the DS body, yet the arm is 0.4 m clear.
  const std::vector<double> q(5, 0.0);
  ClearancePair which;
  EXPECT_NEAR(m.min_clearance(q.data(), &which), 0.4, 1e-9);
  EXPECT_NE(which.link_a, "slew_link");
}

// The rail arm's turret turns about the yaw axis 5 mm off the DS surface and slides only along
// the DS axis: a gap no joint changes, inside the clearance. Checked, it rejected every pose.
TEST(AllowedCollisions, RailArmTurretKeepsItsFixedGapToTheDsUnchecked) {
  const std::filesystem::path urdf = testing::model_dir() / "rail_6dof.urdf";
  const KinematicChain chain = KinematicChain::FromUrdfFile(urdf);
  const ClearanceModel m = ClearanceModel::Load(chain, urdf);
  EXPECT_FALSE(checks(m, "turret", "ds_body"));
  // Stretched out away from the DS, at any rail position and turn of the turret, the arm is clear.
  for (const double rail : {-0.5, 0.0, 0.5}) {
    for (const double yaw : {-1.2, 0.0, 1.2}) {
      const std::vector<double> q{rail, yaw, 0.0, 0.0, 0.0, 0.0};
      EXPECT_GE(m.min_clearance(q.data()), kDefaultClearanceM) << "rail " << rail << " yaw " << yaw;
    }
  }
}

TEST(AllowedCollisions, WithoutSrdfTheUpperArmIsCheckedAgainstTheDs) {
  const auto dir = scratch_model_dir();
  const auto urdf = dir / "reference_5dof.urdf";
  const KinematicChain chain = KinematicChain::FromUrdfFile(urdf);
  const ClearanceModel m = ClearanceModel::Load(chain, urdf);
  EXPECT_TRUE(m.srdf_path().empty());
  EXPECT_TRUE(m.allowed_collisions().empty());
  EXPECT_TRUE(checks(m, "upper_arm", "ds_body"));
  // Adjacent through the zero-length base_link and the zero-length wrist: exempt without an SRDF.
  EXPECT_FALSE(checks(m, "slew_link", "ds_body"));
  EXPECT_FALSE(checks(m, "forearm", "gripper"));
  EXPECT_FALSE(checks(m, "upper_arm", "slew_link"));

  // Shoulder raised 0.5 rad: the upper arm's root face tilts into the DS cylinder.
  const std::vector<double> q{0.0, -0.5, 0.0, 0.0, 0.0};
  ClearancePair which;
  EXPECT_LT(m.min_clearance(q.data(), &which), 0.0);
  EXPECT_EQ(which.link_a, "upper_arm");
  EXPECT_EQ(which.link_b, "ds_body");
  EXPECT_GT(reference_clearance().min_clearance(q.data()), 0.1);
}

TEST(AllowedCollisions, AnExplicitSrdfIsTheOneRead) {
  const auto dir = scratch_model_dir();
  const auto srdf = dir / "only_upper_arm.srdf";
  write_text(srdf, srdf_with("<disable_collisions link1=\"ds_body\" link2=\"upper_arm\" "
                             "reason=\"Touching by design\"/>"));
  const ClearanceModel m = ClearanceModel::Load(reference_chain(), testing::reference_urdf(), srdf);
  EXPECT_EQ(m.srdf_path(), srdf);
  ASSERT_EQ(m.allowed_collisions().size(), 1u);
  EXPECT_EQ(m.allowed_collisions()[0].reason, "Touching by design");
  EXPECT_FALSE(checks(m, "upper_arm", "ds_body"));
  EXPECT_EQ(m.pairs().size(), reference_clearance().pairs().size());
}

TEST(AllowedCollisions, BadSrdfsGetErrorsNamingFileAndElement) {
  const auto dir = scratch_model_dir();
  const auto urdf = dir / "reference_5dof.urdf";
  const auto srdf = dir / "reference_5dof.srdf";
  const auto expect_error = [&](const std::string& text, const std::vector<std::string>& parts) {
    write_text(srdf, text);
    const std::string error = load_error(urdf);
    EXPECT_NE(error.find(srdf.string()), std::string::npos) << error;
    for (const std::string& part : parts) {
      EXPECT_NE(error.find(part), std::string::npos) << "missing '" << part << "' in: " << error;
    }
  };
  expect_error("<robot name=\"reference_5dof\"><disable_collisions link1=\"a\"", {"malformed XML"});
  expect_error(srdf_with("<disable_collisions link1=\"elbow_link\" link2=\"ds_body\"/>"),
               {"line 3", "link1=\"elbow_link\"", "no link 'elbow_link'"});
  expect_error(srdf_with("<disable_collisions link1=\"forearm\"/>"), {"line 3", "no link2"});
  expect_error("<?xml version=\"1.0\"?><model name=\"reference_5dof\"/>", {"<model>", "<robot>"});
  expect_error(srdf_with("", "other_arm"), {"other_arm", "reference_5dof"});
  expect_error(srdf_with("<disable_default_collisions link=\"forearm\"/>"),
               {"disable_default_collisions", "not supported"});
  EXPECT_NE(load_error(urdf, dir / "absent.srdf").find("absent.srdf: no such file"),
            std::string::npos);
}

TEST(AllowedCollisions, BadGeometryIsRejectedAndMissingMeshesApproximated) {
  const auto dir = scratch_model_dir();
  const auto urdf = dir / "reference_5dof.urdf";
  std::string text = read_text(urdf);
  const std::string gripper_collision =
      "<collision>\n      <origin xyz=\"0.075 0 0\" rpy=\"0 1.5707963267948966 0\"/>\n"
      "      <geometry><cylinder radius=\"0.05\" length=\"0.15\"/></geometry>";
  const auto at = text.find(gripper_collision);
  ASSERT_NE(at, std::string::npos);
  std::string mesh = text;
  mesh.replace(at, gripper_collision.size(),
               "<collision>\n      <origin xyz=\"0 0 0\"/>\n"
               "      <geometry><mesh filename=\"gripper.stl\"/></geometry>");
  write_text(urdf, mesh);
  // Not found: the gripper becomes its bounding capsule, with a warning naming it.
  const ClearanceModel approximated = ClearanceModel::Load(KinematicChain::FromUrdfFile(urdf), urdf);
  ASSERT_EQ(approximated.warnings().size(), 1u);
  EXPECT_NE(approximated.warnings()[0].find("link 'gripper'"), std::string::npos) << approximated.warnings()[0];
  EXPECT_NE(approximated.warnings()[0].find("gripper.stl"), std::string::npos) << approximated.warnings()[0];
  // Found but not a mesh: an error naming the file and the link.
  write_text(dir / "gripper.stl", "this is not a mesh\n");
  std::string error = load_error(urdf);
  EXPECT_NE(error.find("gripper.stl"), std::string::npos) << error;
  EXPECT_NE(error.find("link 'gripper'"), std::string::npos) << error;

  std::string flat = text;
  flat.replace(at, gripper_collision.size(),
               "<collision>\n      <origin xyz=\"0 0 0\"/>\n"
               "      <geometry><box size=\"0.1 0 0.1\"/></geometry>");
  write_text(urdf, flat);
  error = load_error(urdf);
  EXPECT_NE(error.find("link 'gripper'"), std::string::npos) << error;
  EXPECT_NE(error.find("box size y"), std::string::npos) << error;
}

TEST(AllowedCollisions, BoxesAndSpheresAreModelled) {
  // The gripper as a 0.15 x 0.1 x 0.1 box and the DS body as before: at q = 0 the box's inner
  // face is at x = 1.0, so gripper–DS is 0.85 m, as with the cylinder.
  const auto dir = scratch_model_dir();
  const auto urdf = dir / "reference_5dof.urdf";
  std::string text = read_text(urdf);
  const std::string cylinder = "<geometry><cylinder radius=\"0.05\" length=\"0.15\"/></geometry>\n"
                               "    </collision>";
  const auto at = text.find(cylinder);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, cylinder.size(), "<geometry><box size=\"0.1 0.1 0.15\"/></geometry>\n"
                                    "    </collision>");
  write_text(urdf, text);
  std::filesystem::copy_file(testing::model_dir() / "reference_5dof.srdf",
                             dir / "reference_5dof.srdf");
  const ClearanceModel m = ClearanceModel::Load(KinematicChain::FromUrdfFile(urdf), urdf);
  const std::vector<double> q(5, 0.0);
  std::vector<PairDistance> all;
  m.pair_distances(q.data(), &all);
  EXPECT_NEAR(testing::pair_distance(m, all, "gripper", "ds_body"), 0.85, 1e-9);
  EXPECT_NEAR(testing::pair_distance(m, all, "gripper", "upper_arm"), 0.40, 1e-9);
  EXPECT_TRUE(m.is_clear(q.data(), 0.39));
  EXPECT_FALSE(m.is_clear(q.data(), 0.41));

  // The gripper as a sphere of radius 0.05 m centred 0.075 m beyond the wrist: 1.075 - 0.05 - 0.15
  // from the DS body, 1.075 - 0.05 - 0.60 from the upper arm's end face.
  const auto box = text.find("<box size=\"0.1 0.1 0.15\"/>");
  ASSERT_NE(box, std::string::npos);
  text.replace(box, std::string("<box size=\"0.1 0.1 0.15\"/>").size(), "<sphere radius=\"0.05\"/>");
  write_text(urdf, text);
  const ClearanceModel s = ClearanceModel::Load(KinematicChain::FromUrdfFile(urdf), urdf);
  s.pair_distances(q.data(), &all);
  EXPECT_NEAR(testing::pair_distance(s, all, "gripper", "ds_body"), 0.875, 1e-9);
  EXPECT_NEAR(testing::pair_distance(s, all, "gripper", "upper_arm"), 0.425, 1e-9);
}

}  // namespace
}  // namespace dockplan::solver
