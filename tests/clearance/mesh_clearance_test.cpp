// Collision meshes as vendors ship them: package:// meshes found under a package folder become
// FCL BVH models with exact distances; a missing mesh becomes a capsule with a warning; housings
// that meet through geometry-less links are adjacent.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::solver {
namespace {

std::filesystem::path vendor_dir() { return std::filesystem::path(DOCKPLAN_SOURCE_DIR) / "tests/data/vendor"; }
std::filesystem::path vendor_urdf() { return vendor_dir() / "vendor_6dof.urdf"; }

const KinematicChain& vendor_chain() {
  static const KinematicChain chain =
      KinematicChain::FromUrdfFile(vendor_urdf(), {.root_link = {}, .tip_link = "tcp", .joint_limits_yaml = {}});
  return chain;
}

ClearanceModel vendor_clearance() {
  ClearanceOptions options;
  options.package_paths = {vendor_dir() / "packages"};
  return ClearanceModel::Load(vendor_chain(), vendor_urdf(), options);
}

bool checks(const ClearanceModel& m, const std::string& x, const std::string& y) {
  return std::any_of(m.pairs().begin(), m.pairs().end(), [&](const CheckedPair& p) {
    return (p.link_a == x && p.link_b == y) || (p.link_a == y && p.link_b == x);
  });
}

TEST(MeshClearance, MissingMeshBecomesACapsuleWithAWarningNamingTheLink) {
  const ClearanceModel m = vendor_clearance();
  ASSERT_EQ(m.warnings().size(), 1u);
  EXPECT_NE(m.warnings()[0].find("link 'link3'"), std::string::npos) << m.warnings()[0];
  EXPECT_NE(m.warnings()[0].find("forearm.stl"), std::string::npos) << m.warnings()[0];
  // Without the package folder both meshes are approximated, and the warning says why.
  const ClearanceModel bare = ClearanceModel::Load(vendor_chain(), vendor_urdf());
  ASSERT_EQ(bare.warnings().size(), 2u);
  EXPECT_NE(bare.warnings()[0].find("no --package-path"), std::string::npos) << bare.warnings()[0];
}

TEST(MeshClearance, HousingsJoinedThroughGeometrylessLinksAreAdjacent) {
  const ClearanceModel m = vendor_clearance();
  // link1 -> link1_offset (no geometry) -> link2: they overlap at the shoulder by design.
  EXPECT_FALSE(checks(m, "link1", "link2"));
  // link5 -> link6 -> tool0 ...: parent and child as ever; link4 and link6 are not neighbours.
  EXPECT_FALSE(checks(m, "link5", "link6"));
  EXPECT_TRUE(checks(m, "link4", "link6"));
  EXPECT_TRUE(checks(m, "link2", "ds_body"));
  // So the stretched arm is clear (no SRDF next to this URDF).
  const JointVector q = JointVector::Zero(6);
  EXPECT_TRUE(m.srdf_path().empty());
  EXPECT_GT(m.min_clearance(q.data()), 0.0);
}

TEST(MeshClearance, MeshDistanceIsTheBoxDistance) {
  const ClearanceModel m = vendor_clearance();
  // Stretched (q = 0) the upper-arm box spans x' in [0.03, 0.38] along the arm from the shoulder
  // axis at x = 0.3: its face towards the DS (a cylinder of radius 0.2 about z) is at x = 0.33,
  // 0.13 m from the DS surface.
  JointVector q = JointVector::Zero(6);
  std::vector<PairDistance> d;
  m.pair_distances(q.data(), &d);
  const auto& pairs = m.pairs();
  const auto at = std::find_if(pairs.begin(), pairs.end(), [](const CheckedPair& p) {
    return p.link_a == "link2" && p.link_b == "ds_body";
  });
  ASSERT_NE(at, pairs.end());
  const std::size_t k = static_cast<std::size_t>(at - pairs.begin());
  EXPECT_NEAR(d[k].distance_m, 0.13, 1e-6);
  EXPECT_NEAR(d[k].p_a_R.x(), 0.33, 1e-6);
  EXPECT_NEAR(d[k].p_b_R.x(), 0.20, 1e-6);
  // Turned towards the DS (j1 = 180 deg) the box reaches x = 0.3 - 0.38 = -0.08: deep inside.
  q[0] = M_PI;
  m.pair_distances(q.data(), &d);
  EXPECT_LT(d[k].distance_m, -0.1);
  EXPECT_TRUE(d[k].depth_estimated);
  EXPECT_FALSE(m.is_clear(q.data()));
}

}  // namespace
}  // namespace dockplan::solver
