// analysis.json read back: a real (small) analysis written, read and written again gives the same
// bytes and the same fields; malformed files are refused with the field named.

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/planner/dockability_analysis.hpp"

namespace dockplan::planner {
namespace {

const solver::KinematicChain& chain() {
  static const auto c = solver::KinematicChain::FromUrdfFile(DOCKPLAN_SOURCE_DIR "/models/reference_5dof.urdf");
  return c;
}

// Two directions on a 9 x 9 grid near the arm: feasible and infeasible paths, several poses on
// some paths, a guaranteed region.
const Analysis& small_analysis() {
  static const Analysis analysis = [] {
    const Study study = parse_study(R"(
name: roundtrip
directions: {heading_deg: [180, 195], pitch_deg: [0]}
grid: {extent_m: 0.4, step_m: 0.1}
d_th_m: 0.15
v_th_mps: 0.15
vehicle_roll_deg: 5
branch_policy: best
)",
                                    "roundtrip.yaml");
    Analysis a = analyze(chain(), nullptr, study);
    a.model_sha256 = std::string(64, 'b');
    a.limits_sha256 = std::string(64, 'c');
    return a;
  }();
  return analysis;
}

std::string json_text(const Analysis& a) {
  std::ostringstream out;
  write_analysis_json(a, out);
  return out.str();
}

Analysis read_text(const std::string& text) {
  std::istringstream in(text);
  return read_analysis_json(in, "test.json");
}

TEST(AnalysisFiles, WriteReadWriteGivesTheSameBytesAndFields) {
  const Analysis& a = small_analysis();
  ASSERT_FALSE(a.directions.empty());
  ASSERT_FALSE(a.directions[0].poses.empty()) << "the test analysis should have docking poses";
  const std::string text = json_text(a);
  const Analysis b = read_text(text);
  EXPECT_EQ(json_text(b), text);
  // Fields the bytes cannot show directly.
  EXPECT_EQ(b.model_name, a.model_name);
  EXPECT_EQ(b.limits_sha256, a.limits_sha256);
  EXPECT_EQ(b.joint_names, a.joint_names);
  EXPECT_EQ(b.study.name, "roundtrip");
  EXPECT_EQ(b.study.grid.n, a.study.grid.n);
  EXPECT_EQ(b.study.vehicle_roll_rad, a.study.vehicle_roll_rad);
  EXPECT_EQ(b.study.branch_policy, a.study.branch_policy);
  EXPECT_EQ(b.study.mode, a.study.mode);
  EXPECT_EQ(b.study.reference_link, a.study.reference_link);
  ASSERT_EQ(b.study.directions.size(), a.study.directions.size());
  EXPECT_EQ(b.study.directions[1].heading_deg, 195.0);
  ASSERT_EQ(b.directions.size(), a.directions.size());
  for (std::size_t d = 0; d < a.directions.size(); ++d) {
    const DirectionAnalysis& x = a.directions[d];
    const DirectionAnalysis& y = b.directions[d];
    EXPECT_EQ(y.first_pose, x.first_pose);
    EXPECT_EQ(y.pose_count, x.pose_count);
    EXPECT_EQ(y.metric_mps, x.metric_mps);
    EXPECT_EQ(y.best_pose, x.best_pose);
    EXPECT_EQ(y.guaranteed.label, x.guaranteed.label);
    EXPECT_EQ(y.feasible.count, x.feasible.count);
    ASSERT_EQ(y.poses.size(), x.poses.size());
    for (std::size_t p = 0; p < x.poses.size(); ++p) {
      EXPECT_EQ(y.poses[p].i, x.poses[p].i);
      EXPECT_EQ(y.poses[p].j, x.poses[p].j);
      EXPECT_EQ(y.poses[p].q, x.poses[p].q);
      EXPECT_EQ(y.poses[p].clearance_m, x.poses[p].clearance_m);  // +inf: not checked
      EXPECT_EQ(y.poses[p].manipulability, x.poses[p].manipulability);
    }
    EXPECT_EQ(y.mec.has_value(), x.mec.has_value());
    if (x.mec) {
      EXPECT_EQ(y.mec->guaranteed_offset_m, x.mec->guaranteed_offset_m);
    }
    EXPECT_EQ(std::isnan(y.manipulability_spearman), std::isnan(x.manipulability_spearman));
  }
}

// The pose search is recorded, so that an on-demand solve of another direction searches the same
// way; a file from before it was recorded reads as the defaults it was made with.
TEST(AnalysisFiles, FigureTextFromFilesIsEscaped) {
  // Model and study names come from the URDF and the study file: markup in them stays text.
  Analysis a = small_analysis();
  a.model_name = "arm<b>&\"x\"";
  a.study.name = "study</text><script>";
  for (const std::string& svg : {dockability_svg(a), direction_svg(a, 0)}) {
    EXPECT_EQ(svg.find("arm<b>"), std::string::npos);
    EXPECT_EQ(svg.find("<script>"), std::string::npos);
    EXPECT_NE(svg.find("arm&lt;b&gt;&amp;&quot;x&quot;"), std::string::npos);
  }
  EXPECT_NE(dockability_svg(a).find("study&lt;/text&gt;&lt;script&gt;"), std::string::npos);
}

TEST(AnalysisFiles, PoseSearchIsRecorded) {
  Analysis a = small_analysis();
  EXPECT_EQ(a.search, PoseSearch{}) << "analyze() records the search it ran with";
  a.search = PoseSearch{.seed_spacing_m = 0.3, .multistart_seeds = 7, .max_sweeps = 2};
  EXPECT_EQ(read_text(json_text(a)).search, a.search);
  nlohmann::json root = nlohmann::json::parse(json_text(a));
  root.erase("pose_search");
  EXPECT_EQ(read_text(root.dump()).search, PoseSearch{});
}

// Edits the written JSON, reads it and returns the error (empty when it read).
std::string error_after(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json root = nlohmann::json::parse(json_text(small_analysis()));
  edit(root);
  try {
    read_text(root.dump());
  } catch (const AnalysisFileError& e) {
    return e.what();
  }
  return "";
}

// The embedded study obeys a study file's rules: the service re-analyses with it.
TEST(AnalysisFiles, TheEmbeddedStudyIsValidatedLikeAStudyFile) {
  const auto expect_error = [](const std::string& error, const std::string& part) {
    EXPECT_NE(error.find(part), std::string::npos) << "error: '" << error << "', expected to contain '" << part << "'";
  };
  expect_error(error_after([](nlohmann::json& j) { j["study"]["d_th_m"] = 1e12; }),
               "test.json: study.d_th_m = 1e+12: must be at most grid.extent_m = 0.4");
  expect_error(error_after([](nlohmann::json& j) { j["study"]["d_th_m"] = 0.05; }),
               "test.json: study.d_th_m = 0.05: must be above grid.step_m = 0.1");
  expect_error(error_after([](nlohmann::json& j) { j["study"]["v_th_mps"] = -1.0; }),
               "test.json: study.v_th_mps = -1: must be finite and >= 0");
  expect_error(error_after([](nlohmann::json& j) { j["study"]["clearance_m"] = -0.5; }),
               "test.json: study.clearance_m = -0.5: must be finite and >= 0");
  expect_error(error_after([](nlohmann::json& j) { j["study"]["vehicle_roll_rad"] = 4.0; }),
               "test.json: study.vehicle_roll_rad = 4: must be within");
  expect_error(error_after([](nlohmann::json& j) { j["study"]["reference_link"] = ""; }),
               "test.json: study.reference_link: must not be empty");
  expect_error(error_after([](nlohmann::json& j) {
                 j["study"]["grid"] = {{"extent_m", 1000.0}, {"step_m", 1.0}, {"n", 2001}};
               }),
               "test.json: study.grid.extent_m = 1000: must be at most 100");
  expect_error(error_after([](nlohmann::json& j) {
                 j["study"]["grid"] = {{"extent_m", 0.4}, {"step_m", 0.0}, {"n", 9}};
               }),
               "test.json: study.grid.step_m = 0: must be > 0");
  // A pose row for a path far outside the grid: refused, not an overflowing index.
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["poses"][0][0] = 2147483647; }),
               "directions[0].poses[0]: is for path (2147483647, ");
}

TEST(AnalysisFiles, MalformedFilesNameTheField) {
  EXPECT_EQ(error_after([](nlohmann::json&) {}), "");
  const auto expect_error = [](const std::string& error, const std::string& part) {
    EXPECT_NE(error.find(part), std::string::npos) << "error: '" << error << "', expected '" << part << "'";
    EXPECT_EQ(error.rfind("test.json: ", 0), 0u) << error;
  };
  // A null joint value was read as NaN: a pose nothing downstream expects.
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["poses"][0][4] = nullptr; }),
               "directions[0].poses[0][4]: is null, expected a finite number");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["poses"][0][2] = nullptr; }),
               "directions[0].poses[0][2] (s): is null, expected a finite number");
  expect_error(error_after([](nlohmann::json& j) { j["format"] = "dockplan.analysis/0"; }),
               "format: 'dockplan.analysis/0' is not dockplan.analysis/1");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][1].erase("metric_mps"); }),
               "directions[1].metric_mps: missing");
  expect_error(error_after([](nlohmann::json& j) { j["study"].erase("branch_policy"); }),
               "study.branch_policy: missing");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["pose_count"].erase(0); }),
               "directions[0].pose_count: has 80 values, expected 81");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["metric_mps"].push_back(0.1); }),
               "directions[0].metric_mps: has 82 values, expected 81");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["poses"][0].push_back(0.0); }),
               "directions[0].poses[0]: has 9 values, expected i, j, s and 5 joints");
  expect_error(error_after([](nlohmann::json& j) {
                 auto& counts = j["directions"][0]["pose_count"];
                 for (auto& c : counts) {
                   if (c.get<int>() > 0) {
                     c = c.get<int>() + 1;
                     break;
                   }
                 }
               }),
               "directions[0].poses: has ");
  expect_error(error_after([](nlohmann::json& j) { j["study"]["grid"]["n"] = 7; }),
               "test.json: study.grid.n = 7: must be 2 extent_m / step_m + 1 = 9");
  expect_error(error_after([](nlohmann::json& j) { j["study"]["grid"]["step_m"] = "0.1"; }),
               "study.grid.step_m: is string, expected a number");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][1]["heading_deg"] = 200; }),
               "study.directions[1]: ");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["nominal_pose"][0] = 100000; }),
               "directions[0].nominal_pose[0]: 100000 is outside [-1, ");
  expect_error(error_after([](nlohmann::json& j) { j["directions"][0]["optimal"]["mec"] = {{"u_m", 0.0}}; }),
               "directions[0].optimal.mec.v_m: missing");
  expect_error(error_after([](nlohmann::json& j) { j["pose_search"]["seed_spacing_m"] = -0.2; }),
               "pose_search.seed_spacing_m: is -0.2");
  expect_error(error_after([](nlohmann::json& j) { j["pose_search"].erase("max_sweeps"); }),
               "pose_search.max_sweeps: missing");
  expect_error(error_after([](nlohmann::json& j) { j["pose_search"]["multistart_seeds"] = 0; }),
               "pose_search.multistart_seeds: is 0, must be >= 1");
  EXPECT_THROW(read_text("{not json"), AnalysisFileError);
  EXPECT_THROW(read_analysis_file("/nonexistent/analysis.json"), AnalysisFileError);
}

}  // namespace
}  // namespace dockplan::planner
