// Distances of the reference arm in configurations whose geometry is known by hand.
// Reference arm: shoulder axis at (0.15, 0, 0.10), upper arm 0.45 m, forearm 0.40 m, wrist (zero
// length), gripper 0.15 m, every link a cylinder of radius 0.05 m along it; the DS body a vertical
// cylinder of radius 0.15 m about the z axis; the slew housing a vertical cylinder of radius
// 0.05 m from z = 0 to 0.10 m on the mount at x = 0.15 m.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "clearance_fixture.hpp"

namespace dockplan::solver {
namespace {

using testing::pair_distance;
using testing::random_configurations;
using testing::reference_clearance;
constexpr double kPi = std::numbers::pi;

std::vector<PairDistance> distances(const std::vector<double>& q) {
  std::vector<PairDistance> out;
  reference_clearance().pair_distances(q.data(), &out);
  return out;
}

TEST(ClearanceModel, ChecksNonAdjacentPairsMinusTheAllowedCollisions) {
  std::set<std::pair<std::string, std::string>> pairs;
  for (const CheckedPair& p : reference_clearance().pairs()) pairs.insert({p.link_a, p.link_b});
  const std::set<std::pair<std::string, std::string>> expected{
      {"forearm", "ds_body"}, {"gripper", "ds_body"}, {"forearm", "slew_link"},
      {"gripper", "slew_link"}, {"gripper", "upper_arm"}};
  EXPECT_EQ(pairs, expected);
  EXPECT_EQ(reference_clearance().dof(), 5);
}

TEST(ClearanceModel, HorizontalArmDistancesAreAnalytic) {
  // q = 0: the arm lies along +x at z = 0.1. Flat end faces face each other across the gaps.
  const std::vector<double> q(5, 0.0);
  const auto d = distances(q);
  const auto& m = reference_clearance();
  EXPECT_NEAR(pair_distance(m, d, "forearm", "ds_body"), 0.60 - 0.15, 1e-9);
  EXPECT_NEAR(pair_distance(m, d, "gripper", "ds_body"), 1.00 - 0.15, 1e-9);
  EXPECT_NEAR(pair_distance(m, d, "forearm", "slew_link"), 0.60 - 0.20, 1e-9);
  EXPECT_NEAR(pair_distance(m, d, "gripper", "slew_link"), 1.00 - 0.20, 1e-9);
  // Coaxial faces: FCL's libccd GJK alone stalls at the rim-to-rim 0.4123 here.
  EXPECT_NEAR(pair_distance(m, d, "gripper", "upper_arm"), 1.00 - 0.60, 1e-9);

  ClearancePair which;
  EXPECT_NEAR(m.min_clearance(q.data(), &which), 0.40, 1e-9);
  EXPECT_TRUE((which.link_a == "forearm" && which.link_b == "slew_link") ||
              (which.link_a == "gripper" && which.link_b == "upper_arm"))
      << which.link_a << "/" << which.link_b;
  EXPECT_TRUE(m.is_clear(q.data(), 0.39));
  EXPECT_FALSE(m.is_clear(q.data(), 0.41));
}

TEST(ClearanceModel, WitnessPointsLieOnTheBodiesInTheRootFrame) {
  const std::vector<double> q(5, 0.0);
  for (const PairDistance& d : distances(q)) {
    const CheckedPair& p = reference_clearance().pairs()[static_cast<std::size_t>(d.pair)];
    if (p.link_a != "forearm" || p.link_b != "ds_body") continue;
    EXPECT_NEAR(d.p_a_R.x(), 0.60, 1e-9);  // forearm's inner end face
    EXPECT_NEAR(std::hypot(d.p_b_R.x(), d.p_b_R.y()), 0.15, 1e-9);  // on the DS cylinder
    EXPECT_NEAR(d.p_b_R.x(), 0.15, 1e-6);
    EXPECT_NEAR(d.p_a_R.z(), d.p_b_R.z(), 1e-9);
    EXPECT_NEAR(d.n_R.x(), 1.0, 1e-6);  // moving the forearm out along +x opens the gap
  }
}

TEST(ClearanceModel, ElbowDownDistancesAreAnalytic) {
  // Elbow at 90°: forearm and gripper hang straight down from the elbow at x = 0.6.
  const std::vector<double> q{0.0, 0.0, kPi / 2, 0.0, 0.0};
  const auto d = distances(q);
  const auto& m = reference_clearance();
  EXPECT_NEAR(pair_distance(m, d, "forearm", "ds_body"), 0.55 - 0.15, 1e-9);
  EXPECT_NEAR(pair_distance(m, d, "gripper", "ds_body"), 0.55 - 0.15, 1e-9);
  EXPECT_NEAR(pair_distance(m, d, "forearm", "slew_link"), 0.55 - 0.20, 1e-9);
  EXPECT_NEAR(pair_distance(m, d, "gripper", "upper_arm"), 0.35, 1e-9);  // z -0.30 to 0.05
  EXPECT_NEAR(m.min_clearance(q.data()), 0.35, 1e-9);
}

TEST(ClearanceModel, ArmFoldedDownIntoTheDsBodyPenetrates) {
  // Shoulder at 90°: the arm hangs down the DS wall with its axis on the DS surface, so forearm
  // and gripper reach one radius (0.05 m) into the DS body.
  const std::vector<double> q{0.0, kPi / 2, 0.0, 0.0, 0.0};
  const auto d = distances(q);
  const auto& m = reference_clearance();
  EXPECT_NEAR(pair_distance(m, d, "forearm", "ds_body"), -0.05, 1e-5);
  EXPECT_NEAR(pair_distance(m, d, "gripper", "ds_body"), -0.05, 1e-5);
  ClearancePair which;
  EXPECT_NEAR(m.min_clearance(q.data(), &which), -0.05, 1e-5);
  EXPECT_EQ(which.link_b, "ds_body");
  EXPECT_FALSE(which.distance.depth_estimated);
  EXPECT_GT(which.distance.n_R.x(), 0.99);  // out of the DS wall, along +x
  EXPECT_FALSE(m.is_clear(q.data(), 0.0));
  EXPECT_FALSE(m.is_clear(q.data(), -0.04));
  EXPECT_TRUE(m.is_clear(q.data(), -0.06));
}

TEST(ClearanceModel, GripperFoldedBackOntoTheUpperArmIsASelfCollision) {
  // Elbow at 180° (beyond its 150° limit: the model is geometric and takes any q): the forearm lies
  // back along the upper arm and the gripper, coaxial with the upper arm, overlaps its first
  // 0.05 m (x 0.15 to 0.20).
  const std::vector<double> q{0.0, 0.0, kPi, 0.0, 0.0};
  const auto d = distances(q);
  const auto& m = reference_clearance();
  EXPECT_NEAR(pair_distance(m, d, "gripper", "upper_arm"), -0.05, 1e-5);
  EXPECT_NEAR(pair_distance(m, d, "gripper", "slew_link"), -0.05, 1e-5);
  EXPECT_FALSE(m.is_clear(q.data(), 0.0));
  for (const PairDistance& p : d) {
    if (m.pairs()[static_cast<std::size_t>(p.pair)].link_b == "upper_arm") {
      EXPECT_TRUE(m.pairs()[static_cast<std::size_t>(p.pair)].self);
    }
  }
}

// Regression: an iterate of Ipopt's constrained solve of `dockplan ik --heading 180 --pitch 0
// --offset 0 0.1 --mode axis` (the gripper pressed into the DS wall). libccd's EPA asserted on it
// (SIGABRT) inside FCL's signed distance; now the penetration is measured, no abort.
TEST(ClearanceModel, PenetrationThatAbortedInLibccdEpaIsMeasured) {
  const std::vector<double> q{-1.5707506844502783, -0.47790496359101514, -2.6179774346025306,
                              1.5708420190081112, 0.26541823455770797};
  const auto& m = reference_clearance();
  const auto d = distances(q);
  ClearancePair which;
  const double least = m.min_clearance(q.data(), &which);
  EXPECT_TRUE(std::isfinite(least));
  EXPECT_LT(least, 0.0);
  EXPECT_FALSE(m.is_clear(q.data(), 0.0));
  for (const PairDistance& p : d) {
    EXPECT_TRUE(std::isfinite(p.distance_m));
    EXPECT_NEAR(p.n_R.norm(), 1.0, 1e-9);
  }
}

// Penetrating configurations drawn around the one above and over the whole joint box: every
// query returns a finite signed distance with witness points that agree with it.
TEST(ClearanceModel, RandomPenetrationsNeverAbort) {
  const auto& m = reference_clearance();
  const solver::KinematicChain& chain = testing::reference_chain();
  std::mt19937_64 rng(1327);
  std::normal_distribution<double> jitter(0.0, 0.05);
  const JointVector centre =
      (JointVector(5) << -1.5707506844502783, -0.47790496359101514, -2.6179774346025306,
       1.5708420190081112, 0.26541823455770797).finished();
  std::vector<PairDistance> all;
  int penetrating = 0;
  const auto random_q = random_configurations(2000, 1328);
  for (int k = 0; k < 4000; ++k) {
    JointVector q = random_q[static_cast<std::size_t>(k / 2)];
    if (k % 2 == 0) {
      for (int i = 0; i < chain.dof(); ++i) q[i] = centre[i] + jitter(rng);
    }
    m.pair_distances(q.data(), &all);
    for (const PairDistance& p : all) {
      ASSERT_TRUE(std::isfinite(p.distance_m)) << k;
      if (p.distance_m < 0.0) {
        ++penetrating;
        if (!p.depth_estimated) {
          EXPECT_LT((p.p_a_R - p.p_b_R - p.distance_m * p.n_R).norm(), 1e-7) << k;
        }
      }
    }
  }
  EXPECT_GT(penetrating, 200);
}

TEST(ClearanceModel, IsClearAgreesWithMinClearance) {
  const auto& m = reference_clearance();
  int decided = 0;
  for (const JointVector& q : random_configurations(3000, 11)) {
    const double d = m.min_clearance(q.data());
    for (const double c : {0.0, 0.02, 0.05, 0.1, 0.2}) {
      if (std::abs(d - c) < 1e-7) continue;  // within GJK's tolerance of the threshold
      EXPECT_EQ(m.is_clear(q.data(), c), d >= c) << "min clearance " << d << " vs " << c;
      ++decided;
    }
  }
  EXPECT_GT(decided, 14900);
}

TEST(ClearanceModel, MinClearanceIsTheSmallestPairDistance) {
  const auto& m = reference_clearance();
  std::vector<PairDistance> all;
  for (const JointVector& q : random_configurations(1000, 12)) {
    ClearancePair which;
    const double d = m.min_clearance(q.data(), &which);
    m.pair_distances(q.data(), &all);
    ASSERT_EQ(all.size(), m.pairs().size());
    double smallest = std::numeric_limits<double>::infinity();
    for (const PairDistance& p : all) {
      smallest = std::min(smallest, p.distance_m);
      // Witness points: p_a − p_b = distance · n̂, n̂ a unit vector.
      EXPECT_NEAR(p.n_R.norm(), 1.0, 1e-9);
      if (!p.depth_estimated) {
        EXPECT_LT((p.p_a_R - p.p_b_R - p.distance_m * p.n_R).norm(), 1e-7) << p.distance_m;
      }
    }
    EXPECT_NEAR(d, smallest, 1e-12);
    EXPECT_EQ(which.distance.distance_m, d);
    EXPECT_EQ(which.link_a, m.pairs()[static_cast<std::size_t>(which.distance.pair)].link_a);
  }
}

TEST(ClearanceModel, ConcurrentQueriesGiveTheSerialAnswers) {
  const auto& m = reference_clearance();
  const auto qs = random_configurations(400, 13);
  std::vector<double> serial;
  for (const JointVector& q : qs) serial.push_back(m.min_clearance(q.data()));
  std::vector<std::vector<double>> parallel(4, std::vector<double>(qs.size()));
  std::vector<std::vector<char>> clear(4, std::vector<char>(qs.size()));
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      std::vector<PairDistance> all;
      for (std::size_t k = 0; k < qs.size(); ++k) {
        const std::size_t i = (k + 97 * t) % qs.size();  // threads at different configurations
        parallel[t][i] = m.min_clearance(qs[i].data());
        clear[t][i] = m.is_clear(qs[i].data(), 0.02);
        m.pair_distances(qs[i].data(), &all);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (std::size_t t = 0; t < 4; ++t) {
    for (std::size_t i = 0; i < qs.size(); ++i) {
      EXPECT_EQ(parallel[t][i], serial[i]);
      EXPECT_EQ(clear[t][i] != 0, serial[i] >= 0.02);
    }
  }
}

TEST(ClearanceModel, CopiesShareTheModel) {
  const ClearanceModel copy = reference_clearance();
  const std::vector<double> q{0.3, -0.2, 1.0, 0.5, -1.0};
  EXPECT_EQ(copy.min_clearance(q.data()), reference_clearance().min_clearance(q.data()));
  EXPECT_EQ(copy.pairs().size(), reference_clearance().pairs().size());
}

TEST(ClearanceModel, RejectsNonFiniteInput) {
  const auto& m = reference_clearance();
  std::vector<double> q(5, 0.0);
  q[3] = std::nan("");
  std::vector<PairDistance> all;
  EXPECT_THROW(m.min_clearance(q.data()), std::invalid_argument);
  EXPECT_THROW(m.is_clear(q.data()), std::invalid_argument);
  EXPECT_THROW(m.pair_distances(q.data(), &all), std::invalid_argument);
  try {
    m.is_clear(q.data());
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q[3]"), std::string::npos) << e.what();
  }
  q[3] = 0.0;
  EXPECT_THROW(m.is_clear(q.data(), std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(m.is_clear(q.data(), std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::solver
