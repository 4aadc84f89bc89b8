// distance_gradient() against central finite differences of pair_distances().

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "clearance_fixture.hpp"

namespace dockplan::solver {
namespace {

using testing::random_configurations;
using testing::reference_clearance;

// d/dq_i of every pair's distance by central differences with step h.
std::vector<std::vector<double>> finite_differences(const JointVector& q, double h) {
  const auto& m = reference_clearance();
  std::vector<std::vector<double>> fd(m.pairs().size(), std::vector<double>(q.size()));
  std::vector<PairDistance> plus, minus;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    JointVector qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    m.pair_distances(qp.data(), &plus);
    m.pair_distances(qm.data(), &minus);
    for (std::size_t k = 0; k < plus.size(); ++k) {
      fd[k][static_cast<std::size_t>(i)] = (plus[k].distance_m - minus[k].distance_m) / (2 * h);
    }
  }
  return fd;
}

TEST(ClearanceGradient, MatchesCentralDifferencesAtCollisionFreeConfigurations) {
  const auto& m = reference_clearance();
  int checked = 0;
  std::vector<PairDistance> all;
  double grad[kMaxDof];
  for (const JointVector& q : random_configurations(400, 21)) {
    if (m.min_clearance(q.data()) < 0.01) continue;
    m.pair_distances(q.data(), &all);
    const auto fd = finite_differences(q, 1e-5);
    for (std::size_t k = 0; k < all.size(); ++k) {
      m.distance_gradient(q.data(), all[k], grad);
      for (int i = 0; i < m.dof(); ++i) {
        EXPECT_NEAR(grad[i], fd[k][static_cast<std::size_t>(i)], 2e-5)
            << "pair " << m.pairs()[k].link_a << "/" << m.pairs()[k].link_b << " joint " << i
            << " at distance " << all[k].distance_m;
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(ClearanceGradient, JointsMovingBothBodiesDoNotChangeTheirDistance) {
  const auto& m = reference_clearance();
  std::vector<PairDistance> all;
  double grad[kMaxDof];
  for (const JointVector& q : random_configurations(50, 22)) {
    m.pair_distances(q.data(), &all);
    for (const PairDistance& d : all) {
      if (!m.pairs()[static_cast<std::size_t>(d.pair)].self || d.distance_m <= 0.0) continue;
      m.distance_gradient(q.data(), d, grad);
      // Every self pair here involves the forearm or gripper against slew_link or upper_arm:
      // slew (joint 0) carries both bodies rigidly.
      EXPECT_NEAR(grad[0], 0.0, 1e-9);
    }
  }
}

TEST(ClearanceGradient, PenetrationGradientPointsOutOfTheDs) {
  // Shoulder at 1.65 rad (past straight down): the elbow is at x = 0.114 m, inside the DS body, and
  // the forearm with it. Raising the arm (shoulder towards 0) pulls it out, so the signed distance
  // falls as the shoulder angle grows.
  const auto& m = reference_clearance();
  JointVector q(5);
  q << 0.0, 1.65, 0.0, 0.0, 0.0;
  std::vector<PairDistance> all;
  m.pair_distances(q.data(), &all);
  const auto fd = finite_differences(q, 1e-3);
  double grad[kMaxDof];
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (m.pairs()[k].link_a != "forearm" || m.pairs()[k].link_b != "ds_body") continue;
    ASSERT_LT(all[k].distance_m, 0.0);
    m.distance_gradient(q.data(), all[k], grad);
    EXPECT_LT(grad[1], 0.0);
    for (int i = 0; i < m.dof(); ++i) EXPECT_NEAR(grad[i], fd[k][static_cast<std::size_t>(i)], 5e-3);
  }
}

TEST(ClearanceGradient, FarPairsMayReportTheirCapsuleBoundWithItsGradient) {
  // With exact_below_m, pairs whose capsules are at least that far apart report the capsule
  // distance: a lower bound of the exact distance, and distance_gradient() differentiates it.
  const auto& m = reference_clearance();
  std::vector<PairDistance> exact, bounded, plus, minus;
  double grad[kMaxDof];
  int bounds = 0;
  for (const JointVector& q : random_configurations(200, 23)) {
    m.pair_distances(q.data(), &exact);
    m.pair_distances(q.data(), &bounded, 0.1);
    for (std::size_t k = 0; k < exact.size(); ++k) {
      if (!bounded[k].bound_only) {
        EXPECT_EQ(bounded[k].distance_m, exact[k].distance_m);
        continue;
      }
      ++bounds;
      EXPECT_GE(bounded[k].distance_m, 0.1);
      EXPECT_LE(bounded[k].distance_m, exact[k].distance_m + 1e-12);
      m.distance_gradient(q.data(), bounded[k], grad);
      for (Eigen::Index i = 0; i < q.size(); ++i) {
        JointVector qp = q, qm = q;
        qp[i] += 1e-6;
        qm[i] -= 1e-6;
        m.pair_distances(qp.data(), &plus, 0.0);
        m.pair_distances(qm.data(), &minus, 0.0);
        if (!plus[k].bound_only || !minus[k].bound_only) continue;
        EXPECT_NEAR(grad[i], (plus[k].distance_m - minus[k].distance_m) / 2e-6, 1e-6);
      }
    }
  }
  EXPECT_GT(bounds, 100);
}

TEST(ClearanceGradient, RejectsAPairNotOfTheModel) {
  const std::vector<double> q(5, 0.0);
  double grad[kMaxDof];
  PairDistance d;
  EXPECT_THROW(reference_clearance().distance_gradient(q.data(), d, grad), std::invalid_argument);
  d.pair = 99;
  EXPECT_THROW(reference_clearance().distance_gradient(q.data(), d, grad), std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::solver
