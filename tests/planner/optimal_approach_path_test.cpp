#include "dockplan/planner/optimal_approach_path.hpp"

#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

namespace dockplan::planner {
namespace {

// A 21 x 21 grid, step 0.1 m, offsets -1 ... +1 m; index 10 is offset 0.
PathGrid grid21() { return {.extent_m = 1.0, .step_m = 0.1, .n = 21}; }

std::vector<char> region(const std::function<bool(int di, int dj)>& inside) {
  std::vector<char> q(21 * 21, 0);
  for (int i = 0; i < 21; ++i) {
    for (int j = 0; j < 21; ++j) q[i * 21 + j] = inside(i - 10, j - 10) ? 1 : 0;
  }
  return q;
}

TEST(OptimalApproachPath, ConvexDiscBothAtTheCentre) {
  const auto q = region([](int a, int b) { return a * a + b * b <= 9; });
  const auto paths = optimal_approach_paths(q, grid21());
  ASSERT_TRUE(paths.mec && paths.inscribed);
  EXPECT_NEAR(paths.mec->u_m, 0.0, 1e-12);
  EXPECT_NEAR(paths.mec->v_m, 0.0, 1e-12);
  EXPECT_NEAR(paths.mec->radius_m, 0.3, 1e-12);
  // Nearest path outside the disc: (3, 1), √10 steps away.
  EXPECT_NEAR(paths.mec->guaranteed_offset_m, 0.1 * std::sqrt(10.0), 1e-12);
  EXPECT_TRUE(paths.mec->in_region);
  EXPECT_NEAR(paths.inscribed->u_m, 0.0, 1e-12);
  EXPECT_NEAR(paths.inscribed->v_m, 0.0, 1e-12);
  EXPECT_NEAR(paths.inscribed->guaranteed_offset_m, 0.1 * std::sqrt(10.0), 1e-12);
}

TEST(OptimalApproachPath, OffCentreRectangleExactCentre) {
  // Rows 2..7 by columns 12..15: MEC centre (4.5, 13.5) in grid units, half-diagonal radius.
  std::vector<char> q(21 * 21, 0);
  for (int i = 2; i <= 7; ++i) {
    for (int j = 12; j <= 15; ++j) q[i * 21 + j] = 1;
  }
  const auto paths = optimal_approach_paths(q, grid21());
  ASSERT_TRUE(paths.mec);
  EXPECT_NEAR(paths.mec->u_m, -1.0 + 0.45, 1e-12);
  EXPECT_NEAR(paths.mec->v_m, -1.0 + 1.35, 1e-12);
  EXPECT_NEAR(paths.mec->radius_m, 0.1 * std::hypot(2.5, 1.5), 1e-12);
  // The centre is equidistant from four paths of Q; nearest outside: (1.5 or 2, ...) -> (4.5, 11)
  // and (4.5, 16) are 2.5 steps away, (1, 13.5) 3.5 steps.
  EXPECT_TRUE(paths.mec->in_region);
  EXPECT_NEAR(paths.mec->guaranteed_offset_m, 0.1 * std::hypot(0.5, 2.5), 1e-12);
}

TEST(OptimalApproachPath, NonConvexRegionSeparatesTheTwo) {
  // An annulus: the MEC centre is the hole, outside Q, so its guaranteed offset is 0; the largest
  // inscribed circle sits in the ring with a positive offset.
  const auto q = region([](int a, int b) {
    const int r2 = a * a + b * b;
    return r2 >= 16 && r2 <= 64;
  });
  const auto paths = optimal_approach_paths(q, grid21());
  ASSERT_TRUE(paths.mec && paths.inscribed);
  EXPECT_NEAR(paths.mec->u_m, 0.0, 1e-12);
  EXPECT_NEAR(paths.mec->v_m, 0.0, 1e-12);
  EXPECT_NEAR(paths.mec->radius_m, 0.8, 1e-12);
  EXPECT_FALSE(paths.mec->in_region);
  EXPECT_EQ(paths.mec->guaranteed_offset_m, 0.0);
  EXPECT_TRUE(paths.inscribed->in_region);
  EXPECT_GE(paths.inscribed->guaranteed_offset_m, 0.2 - 1e-12);
  const double r = std::hypot(paths.inscribed->u_m, paths.inscribed->v_m);
  EXPECT_GE(r, 0.4 - 1e-12);
  EXPECT_LE(r, 0.8 + 1e-12);
}

TEST(OptimalApproachPath, SinglePath) {
  const auto q = region([](int a, int b) { return a == 3 && b == -2; });
  const auto paths = optimal_approach_paths(q, grid21());
  ASSERT_TRUE(paths.mec && paths.inscribed);
  EXPECT_NEAR(paths.mec->u_m, 0.3, 1e-12);
  EXPECT_NEAR(paths.mec->v_m, -0.2, 1e-12);
  EXPECT_EQ(paths.mec->radius_m, 0.0);
  EXPECT_NEAR(paths.mec->guaranteed_offset_m, 0.1, 1e-12);
  EXPECT_NEAR(paths.inscribed->u_m, 0.3, 1e-12);
  EXPECT_NEAR(paths.inscribed->guaranteed_offset_m, 0.1, 1e-12);
}

TEST(OptimalApproachPath, EmptyRegionHasNoOptimalPath) {
  const auto paths = optimal_approach_paths(std::vector<char>(21 * 21, 0), grid21());
  EXPECT_FALSE(paths.mec);
  EXPECT_FALSE(paths.inscribed);
}

TEST(OptimalApproachPath, PathsOffTheGridAreNotInQ) {
  // Q is the whole grid: the nearest path outside Q is off the grid, 11 steps from the centre.
  const auto paths = optimal_approach_paths(std::vector<char>(21 * 21, 1), grid21());
  ASSERT_TRUE(paths.inscribed && paths.mec);
  EXPECT_NEAR(paths.inscribed->u_m, 0.0, 1e-12);
  EXPECT_NEAR(paths.inscribed->guaranteed_offset_m, 1.1, 1e-12);
  EXPECT_NEAR(paths.mec->radius_m, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(paths.mec->guaranteed_offset_m, 1.1, 1e-12);
}

TEST(OptimalApproachPath, WrongSizeIsRejected) {
  EXPECT_THROW(optimal_approach_paths(std::vector<char>(10, 1), grid21()), std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::planner
