#include "dockplan/planner/approach_region.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace dockplan::planner {
namespace {

TEST(ApproachRegion, LabelsComponentsInFlatOrder) {
  // 4 x 4, two components: a 2 x 2 block top-left and an L bottom-right; a diagonal touch does
  // not connect (4-neighbourhood).
  const std::vector<char> in = {1, 1, 0, 0,  //
                                1, 1, 0, 0,  //
                                0, 0, 1, 1,  //
                                0, 0, 0, 1};
  const std::vector<double> offsets = {-0.3, -0.1, 0.1, 0.3};
  const RegionMap map = label_regions(in, offsets);
  EXPECT_EQ(map.count, 7);
  ASSERT_EQ(map.components.size(), 2u);
  EXPECT_EQ(map.components[0].path_count, 4);
  EXPECT_EQ(map.components[1].path_count, 3);
  EXPECT_DOUBLE_EQ(map.components[0].centroid_u_m, -0.2);
  EXPECT_DOUBLE_EQ(map.components[0].u_max_m, -0.1);
  EXPECT_DOUBLE_EQ(map.components[1].v_min_m, 0.1);
  EXPECT_EQ(map.label[0], 0);
  EXPECT_EQ(map.label[10], 1);
  EXPECT_EQ(map.label[15], 1);
  EXPECT_EQ(map.label[2], -1);
}

TEST(ApproachRegion, EmptySetHasNoComponents) {
  const RegionMap map = label_regions(std::vector<char>(9, 0), std::vector<double>{-1, 0, 1});
  EXPECT_EQ(map.count, 0);
  EXPECT_TRUE(map.components.empty());
}

TEST(ApproachRegion, WrongSizeIsRejected) {
  EXPECT_THROW(label_regions(std::vector<char>(8, 0), std::vector<double>{-1, 0, 1}),
               std::invalid_argument);
}

}  // namespace
}  // namespace dockplan::planner
