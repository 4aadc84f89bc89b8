#include "dockplan/planner/study.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dockplan/planner/dockability_analysis.hpp"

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

TEST(Study, DirectionCountsAreRefusedBeforeTheyAreLaidOut) {
  // 8000 x 8000 listed directions: refused by count, not after laying out 64 million of them.
  std::string list = "[0";
  for (int k = 1; k < 8000; ++k) list += ",0";
  list += "]";
  EXPECT_THAT(error_of("directions: {heading_deg: " + list + ", pitch_deg: " + list +
                       "}\ngrid: {extent_m: 0.2, step_m: 0.1}\nd_th_m: 0.15\nv_th_mps: 0.1\n"),
              AllOf(HasSubstr("directions = 8000 headings x 8000 pitches"), HasSubstr("more than 50000000 paths")));
  // A range whose count overflows: named by its step, not an empty list.
  EXPECT_THAT(error_of("directions: {heading_deg: {from: 0, to: 1e300, step: 1e-300}, pitch_deg: [0]}\n"
                       "grid: {extent_m: 0.2, step_m: 0.1}\nd_th_m: 0.15\nv_th_mps: 0.1\n"),
              HasSubstr("directions.heading_deg.step = 1e-300: gives more than 10000 values"));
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

// yaml-cpp throws its own error for a key that is not a scalar: the study names it instead
// (found by the fuzz target).
TEST(Study, AKeyThatIsNotANameIsAStudyError) {
  EXPECT_THAT(error_of(kValid + "? [a, b]\n: 1\n"), HasSubstr("s.yaml: <top level>: the key at line 8 is not a name"));
  EXPECT_THAT(error_of("directions: {? {x: 1}: 2}\n"), HasSubstr("s.yaml: directions: the key at line 1 is not a name"));
}

TEST(Study, MissingFileIsNamed) {
  try {
    load_study("/nonexistent/study.yaml");
    FAIL();
  } catch (const StudyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/study.yaml"));
  }
}

const solver::KinematicChain& reference_chain() {
  static const auto chain = solver::KinematicChain::FromUrdfFile(DOCKPLAN_SOURCE_DIR "/models/reference_5dof.urdf");
  return chain;
}

std::string reach_error(const Study& study) {
  try {
    check_study_reach(study, reference_chain(), "s.yaml");
  } catch (const StudyError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Study, TheGridExtentIsBoundedByTheArmsReach) {
  const double bound = study_extent_bound(parse_study(kValid, "s.yaml"), reference_chain());
  // The reference arm reaches 1 m (reach_upper_bound sums its links); every shipped study fits.
  EXPECT_GT(bound, 2.0);
  EXPECT_LT(bound, 3.0);
  for (const char* name : {"quick", "reference", "docking"}) {
    const Study study = load_study(std::string(DOCKPLAN_SOURCE_DIR) + "/models/studies/" + name + ".yaml");
    EXPECT_EQ(reach_error(study), "no error") << name;
  }
  const auto hitl = solver::KinematicChain::FromUrdfFile(DOCKPLAN_SOURCE_DIR "/models/hitl_4dof.urdf");
  EXPECT_NO_THROW(check_study_reach(load_study(DOCKPLAN_SOURCE_DIR "/models/studies/hitl.yaml"), hitl, "hitl.yaml"));
  // 50 m on a 1 m arm: within the file's own bounds, refused for this arm.
  const Study wide = parse_study(R"(
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 50, step_m: 0.5}
d_th_m: 1
v_th_mps: 0.1
)", "s.yaml");
  EXPECT_THAT(reach_error(wide), AllOf(HasSubstr("s.yaml: grid.extent_m = 50: must be at most "),
                                       HasSubstr(" m, twice what arm "), HasSubstr("reference link base_link")));
}

TEST(Study, AnalyzeRefusesAStudyWiderThanTheArmReaches) {
  const Study wide = parse_study(R"(
name: wide
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 20, step_m: 0.5}
d_th_m: 1
v_th_mps: 0.1
)", "wide.yaml");
  try {
    analyze(reference_chain(), nullptr, wide);
    FAIL() << "a 20 m grid on a 1 m arm was analysed";
  } catch (const StudyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("study 'wide': grid.extent_m = 20: must be at most 2.2 m"));
  }
}

TEST(Study, ValidationAppliesToStudiesNotReadFromAFile) {
  Study study = parse_study(kValid, "s.yaml");
  EXPECT_NO_THROW(validate_study(study, "built"));
  const auto error = [](const Study& s) {
    try {
      validate_study(s, "built", "study.");
    } catch (const StudyError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Study bad = study;
  bad.grid.n = 7;
  EXPECT_THAT(error(bad), HasSubstr("built: study.grid.n = 7: must be 2 extent_m / step_m + 1 = 25"));
  bad = study;
  bad.d_th_m = 1e12;
  EXPECT_THAT(error(bad), HasSubstr("built: study.d_th_m = 1e+12: must be at most grid.extent_m = 1.2"));
  bad = study;
  bad.directions.clear();
  EXPECT_THAT(error(bad), HasSubstr("built: study.directions: must give at least one direction"));
  bad = study;
  bad.directions[0].pitch_deg = std::nan("");
  EXPECT_THAT(error(bad), HasSubstr("built: study.directions.pitch_deg = nan"));
  bad = study;
  bad.vehicle_roll_rad = 7.0;
  EXPECT_THAT(error(bad), HasSubstr("built: study.vehicle_roll_rad = 7"));
}

}  // namespace
}  // namespace dockplan::planner
