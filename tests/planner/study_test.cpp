#include "dockplan/planner/study.hpp"

#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace dockplan::planner {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kValid = R"(
directions:
  heading_deg: [180, 210]
  pitch_deg: {from: 0, to: 15, step: 15}
grid: {extent_m: 1.2, step_m: 0.1}
d_th_m: 0.25
v_th_mps: 0.15
)";

std::string error_of(const std::string& yaml) {
  try {
    parse_study(yaml, "s.yaml");
  } catch (const StudyError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Study, ShippedStudiesLoad) {
  const Study quick = load_study(DOCKPLAN_SOURCE_DIR "/models/studies/quick.yaml");
  EXPECT_EQ(quick.name, "quick");
  ASSERT_EQ(quick.directions.size(), 4u);
  EXPECT_EQ(quick.directions[1].heading_deg, 180.0);
  EXPECT_EQ(quick.directions[1].pitch_deg, 15.0);
  EXPECT_EQ(quick.grid.n, 25);
  EXPECT_FALSE(quick.collision_checking);
  const Study reference = load_study(DOCKPLAN_SOURCE_DIR "/models/studies/reference.yaml");
  EXPECT_EQ(reference.directions.size(), 35u);
  EXPECT_EQ(reference.grid.n, 105);
  EXPECT_TRUE(reference.collision_checking);
  EXPECT_DOUBLE_EQ(reference.clearance_m, 0.02);
}

TEST(Study, DefaultsAndRanges) {
  const Study s = parse_study(kValid, "s.yaml");
  ASSERT_EQ(s.directions.size(), 4u);
  EXPECT_EQ(s.directions[0].heading_deg, 180.0);
  EXPECT_EQ(s.directions[0].pitch_deg, 0.0);
  EXPECT_EQ(s.directions[3].heading_deg, 210.0);
  EXPECT_EQ(s.directions[3].pitch_deg, 15.0);
  EXPECT_EQ(s.grid.n, 25);
  EXPECT_NEAR(s.grid.offset(0), -1.2, 1e-12);
  EXPECT_NEAR(s.grid.offset(24), 1.2, 1e-12);
  EXPECT_EQ(s.mode, solver::OrientationMode::kFull);
  EXPECT_EQ(s.branch_policy, BranchPolicy::kBest);
  EXPECT_FALSE(s.acceleration_aware);
  EXPECT_EQ(s.reference_link, "base_link");
  EXPECT_DOUBLE_EQ(s.clearance_m, 0.02);
}

TEST(Study, OptionalKeysParse) {
  const Study s = parse_study(kValid +
                                  "orientation_mode: axis\nbranch_policy: continuity\n"
                                  "acceleration_aware: true\nvehicle_roll_deg: 90\n"
                                  "collision_checking: true\nclearance_m: 0.05\n",
                              "s.yaml");
  EXPECT_EQ(s.mode, solver::OrientationMode::kAxis);
  EXPECT_EQ(s.branch_policy, BranchPolicy::kContinuity);
  EXPECT_TRUE(s.acceleration_aware);
  EXPECT_TRUE(s.collision_checking);
  EXPECT_NEAR(s.vehicle_roll_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.clearance_m, 0.05);
}

TEST(Study, NegativeStepNamesTheKey) {
  EXPECT_THAT(error_of(R"(
directions: {heading_deg: {from: 180, to: 210, step: -15}, pitch_deg: [0]}
grid: {extent_m: 1.2, step_m: 0.1}
d_th_m: 0.25
v_th_mps: 0.15
)"),
              HasSubstr("directions.heading_deg.step = -15"));
  EXPECT_THAT(error_of(R"(
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 1.2, step_m: -0.1}
d_th_m: 0.25
v_th_mps: 0.15
)"),
              HasSubstr("grid.step_m = -0.1"));
}

TEST(Study, DthBelowStepNamesTheKey) {
  EXPECT_THAT(error_of(R"(
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 1.2, step_m: 0.1}
d_th_m: 0.05
v_th_mps: 0.15
)"),
              HasSubstr("d_th_m = 0.05"));
}

TEST(Study, UnknownKeysAreNamed) {
  EXPECT_THAT(error_of(kValid + "speed_limit: 3\n"), HasSubstr("speed_limit: unknown key"));
  EXPECT_THAT(error_of(R"(
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 1.2, step_m: 0.1, stride: 2}
d_th_m: 0.25
v_th_mps: 0.15
)"),
              HasSubstr("grid.stride: unknown key"));
}

TEST(Study, SizeKeysHaveUpperBoundsNamingKeyValueAndBound) {
  const auto study = [](const std::string& directions, const std::string& grid, const std::string& d_th) {
    return "directions: " + directions + "\ngrid: " + grid + "\nd_th_m: " + d_th + "\nv_th_mps: 0.1\n";
  };
  const std::string one = "{heading_deg: [180], pitch_deg: [0]}";
  // d_th_m far beyond the grid: the neighbour loop overflowed (1e12 / 0.1 per side).
  EXPECT_THAT(error_of(study(one, "{extent_m: 1.2, step_m: 0.1}", "1e12")),
              AllOf(HasSubstr("d_th_m = 1e+12"), HasSubstr("at most grid.extent_m = 1.2")));
  // 1000 m at a 1 mm step: refused before any path is laid out.
  EXPECT_THAT(error_of(study(one, "{extent_m: 1000, step_m: 0.001}", "0.25")),
              AllOf(HasSubstr("grid.extent_m = 1000"), HasSubstr("at most 100")));
  // Within each key's own range, but too much work together.
  EXPECT_THAT(error_of(study(one, "{extent_m: 1, step_m: 0.001}", "1")),
              AllOf(HasSubstr("d_th_m = 1"), HasSubstr("neighbours, more than")));
  EXPECT_THAT(error_of(study("{heading_deg: {from: -360, to: 360, step: 0.1}, pitch_deg: {from: -89, to: 89, step: 0.1}}",
                             "{extent_m: 0.2, step_m: 0.1}", "0.15")),
              AllOf(HasSubstr("directions x 5^2 paths"), HasSubstr("more than 50000000 paths")));
}

TEST(Study, BadValuesAreNamed) {
  EXPECT_THAT(error_of(kValid + "orientation_mode: sideways\n"), HasSubstr("orientation_mode = sideways"));
  EXPECT_THAT(error_of(kValid + "branch_policy: worst\n"), HasSubstr("branch_policy = worst"));
  EXPECT_THAT(error_of(kValid + "acceleration_aware: maybe\n"), HasSubstr("acceleration_aware = maybe"));
  EXPECT_THAT(error_of(kValid + "clearance_m: -1\n"), HasSubstr("clearance_m = -1"));
  EXPECT_THAT(error_of("directions: {heading_deg: [180], pitch_deg: [90]}\n"
                       "grid: {extent_m: 1.2, step_m: 0.1}\nd_th_m: 0.25\nv_th_mps: 0.1\n"),
              HasSubstr("directions.pitch_deg = 90"));
  EXPECT_THAT(error_of("directions: {heading_deg: [180], pitch_deg: [0]}\n"
                       "grid: {extent_m: 1.2, step_m: 0.7}\nd_th_m: 0.9\nv_th_mps: 0.1\n"),
              HasSubstr("grid.step_m = 0.7"));
  EXPECT_THAT(error_of("directions: {heading_deg: [180], pitch_deg: [0]}\n"
                       "grid: {extent_m: 1.2, step_m: 0.1}\nd_th_m: .nan\nv_th_mps: 0.1\n"),
              HasSubstr("d_th_m"));
  EXPECT_THAT(error_of("directions: {heading_deg: [180], pitch_deg: [0]}\n"
                       "grid: {extent_m: 1.2, step_m: 0.1}\nd_th_m: 0.25\n"),
              HasSubstr("v_th_mps: missing"));
  EXPECT_THAT(error_of("directions: [1, 2\n"), HasSubstr("malformed YAML"));
}

TEST(Study, MissingFileIsNamed) {
  try {
    load_study("/nonexistent/study.yaml");
    FAIL();
  } catch (const StudyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/study.yaml"));
  }
}

}  // namespace
}  // namespace dockplan::planner
