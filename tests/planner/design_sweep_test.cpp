// Sweep files: parsing, refusals by name, sampling, candidate models, the Pareto front.

#include "dockplan/planner/design_sweep.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kModels = std::filesystem::path(DOCKPLAN_SOURCE_DIR) / "models";

class SweepFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("dockplan-sweep-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A sweep file with the given parameters block (and extra top-level lines).
  std::filesystem::path write(const std::string& parameters, const std::string& extra = "") {
    const auto path = dir_ / "s.yaml";
    std::ofstream(path) << "model: " << (kModels / "reference_5dof.urdf").string() << "\n"
                        << "study: " << (kModels / "studies" / "design_quick.yaml").string() << "\n"
                        << extra << "parameters:\n"
                        << parameters;
    return path;
  }
  std::string error_of(const std::string& parameters, const std::string& extra = "") {
    try {
      load_sweep(write(parameters, extra));
    } catch (const SweepError& e) {
      return e.what();
    }
    return "(no error)";
  }

  std::filesystem::path dir_;
};

TEST_F(SweepFile, GridIsEveryCombinationFirstParameterSlowest) {
  const auto sweep = load_sweep(write("  - mount: x\n    values_m: [0.1, 0.2]\n"
                                      "  - joint: elbow\n    origin: x\n    range_m: {from: 0.4, to: 0.6, step: 0.1}\n"));
  ASSERT_EQ(sweep.candidates.size(), 6u);
  EXPECT_EQ(sweep.parameters[0].joint, "mount");  // the joint whose child is the reference link
  EXPECT_EQ(sweep.parameters[0].name, "mount.origin.x_m");
  EXPECT_DOUBLE_EQ(sweep.candidates[0][0], 0.1);
  EXPECT_DOUBLE_EQ(sweep.candidates[2][1], 0.6);
  EXPECT_DOUBLE_EQ(sweep.candidates[3][0], 0.2);
  EXPECT_DOUBLE_EQ(sweep.candidates[3][1], 0.4);
}

TEST_F(SweepFile, AnglesAndSpeedsAreReadInTheirKeysUnits) {
  const auto sweep = load_sweep(write("  - joint: shoulder\n    limit: velocity\n    values_deg_s: [90]\n"
                                      "  - joint: mount\n    origin: yaw\n    values_deg: [180]\n"));
  EXPECT_NEAR(sweep.candidates[0][0], 3.14159265358979 / 2, 1e-12);
  EXPECT_NEAR(sweep.candidates[0][1], 3.14159265358979, 1e-12);
}

TEST_F(SweepFile, BadParameterPathsAreRefusedByName) {
  EXPECT_THAT(error_of("  - joint: elbo\n    origin: x\n    values_m: [0.4]\n"),
              HasSubstr("parameters[0].joint = elbo: no such joint"));
  EXPECT_THAT(error_of("  - joint: elbow\n    origin: w\n    values_m: [0.4]\n"),
              HasSubstr("parameters[0].origin = w: must be x, y, z, roll, pitch or yaw"));
  EXPECT_THAT(error_of("  - joint: elbow\n    limit: torque\n    values_deg: [1]\n"),
              HasSubstr("parameters[0].limit = torque"));
  EXPECT_THAT(error_of("  - joint: mount\n    limit: velocity\n    values_m_s: [1]\n"),
              HasSubstr("parameters[0].joint = mount: is a fixed joint"));
  EXPECT_THAT(error_of("  - joint: elbow\n    origin: x\n    values_deg: [1]\n"),
              HasSubstr("parameters[0].values_deg: this parameter is in m"));
  EXPECT_THAT(error_of("  - joint: elbow\n    limit: velocity\n    values_deg_s: [30, 0]\n"),
              HasSubstr("parameters[0].values_deg_s[1] = 0 deg_s: must be > 0"));
  EXPECT_THAT(error_of("  - joint: elbow\n    limit: lower\n    values_deg: [170]\n"),
              HasSubstr("candidate c0000 gives joint elbow lower limit"));
  EXPECT_THAT(error_of("  - joint: elbow\n    origin: x\n    values_m: [1000]\n"),
              HasSubstr("values_m[0] = 1000 m: must be within ±100 m"));
  EXPECT_THAT(error_of("  - joint: elbow\n    origin: x\n    values_m: [0.4]\n    colour: red\n"),
              HasSubstr("parameters[0].colour: unknown key"));
  EXPECT_THAT(error_of("  - joint: elbow\n    origin: x\n    values_m: [0.4]\n  - joint: elbow\n    origin: x\n    values_m: [0.5]\n"),
              HasSubstr("parameters[1]"));
  EXPECT_THAT(error_of("  - joint: elbow\n    origin: x\n    values_m: [0.4]\n", "sampling: {method: sobol, count: 4}\n"),
              HasSubstr("sobol and latin_hypercube sampling need bounds_m"));
}

TEST_F(SweepFile, MissingFilesAreNamed) {
  const auto path = dir_ / "s.yaml";
  std::ofstream(path) << "model: nowhere.urdf\nstudy: x.yaml\nparameters: []\n";
  try {
    load_sweep(path);
    FAIL() << "no error";
  } catch (const SweepError& e) {
    EXPECT_THAT(e.what(), HasSubstr("model = " + (dir_ / "nowhere.urdf").string() + ": no such file"));
  }
  EXPECT_THROW(load_sweep(dir_ / "absent.yaml"), SweepError);
}

TEST_F(SweepFile, SampledCandidatesStayInTheirBoxAndAreSeeded) {
  for (const std::string method : {"sobol", "latin_hypercube"}) {
    const std::string sampling = "sampling: {method: " + method + ", count: 32, seed: 3}\n";
    const std::string params = "  - mount: x\n    bounds_m: [0.1, 0.3]\n  - joint: elbow\n    origin: x\n    bounds_m: [0.4, 0.5]\n";
    const auto a = load_sweep(write(params, sampling));
    const auto b = load_sweep(write(params, sampling));
    ASSERT_EQ(a.candidates.size(), 32u) << method;
    EXPECT_EQ(a.candidates, b.candidates) << method;
    std::set<int> strata;
    for (const auto& c : a.candidates) {
      EXPECT_GE(c[0], 0.1);
      EXPECT_LT(c[0], 0.3);
      EXPECT_GE(c[1], 0.4);
      EXPECT_LT(c[1], 0.5);
      strata.insert(static_cast<int>((c[0] - 0.1) / 0.2 * 32));
    }
    // A Latin hypercube puts exactly one of 32 points in each of 32 strata of a dimension.
    if (method == "latin_hypercube") {
      EXPECT_EQ(strata.size(), 32u);
    }
  }
}

TEST_F(SweepFile, CandidateModelCarriesItsValuesAndNothingElse) {
  const auto sweep = load_sweep(write("  - mount: x\n    values_m: [0.3]\n"
                                      "  - joint: elbow\n    limit: velocity\n    values_deg_s: [90]\n"
                                      "  - joint: slew\n    limit: acceleration\n    values_deg_s2: [180]\n"));
  const auto urdf = write_candidate_model(sweep, 0, dir_ / "c");
  const auto base = solver::KinematicChain::FromUrdfFile(kModels / "reference_5dof.urdf");
  const auto chain = solver::KinematicChain::FromUrdfFile(urdf);
  ASSERT_EQ(chain.dof(), base.dof());
  EXPECT_NEAR((chain.joint(0).X_PJ.translation() - base.joint(0).X_PJ.translation()).x(), 0.3 - 0.15, 1e-12);
  EXPECT_NEAR(chain.joint(2).limits.velocity, 3.14159265358979 / 2, 1e-12);
  EXPECT_NEAR(chain.joint(0).limits.acceleration, 3.14159265358979, 1e-12);
  for (int k = 1; k < chain.dof(); ++k) {
    EXPECT_TRUE(chain.joint(k).X_PJ.isApprox(base.joint(k).X_PJ)) << k;
    if (k != 2) {
      EXPECT_DOUBLE_EQ(chain.joint(k).limits.velocity, base.joint(k).limits.velocity) << k;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir_ / "c" / "reference_5dof.srdf"));
}

CandidateResult result(std::size_t index, double cost, double objective) {
  CandidateResult r;
  r.index = index;
  r.cost = cost;
  r.inscribed_worst_m = objective;
  return r;
}

TEST(ParetoFront, KeepsExactlyTheUndominated) {
  // (cost, offset): c2 dominates c1; c3 ties c0 on offset at a higher cost; c4 is the best.
  const std::vector<CandidateResult> rs{result(0, 1.0, 0.2), result(1, 2.0, 0.1), result(2, 1.5, 0.3),
                                        result(3, 3.0, 0.2), result(4, 4.0, 0.5)};
  const auto front = pareto_front(rs, SweepObjective::kInscribed);
  EXPECT_EQ(front, (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_EQ(best_candidate(rs, SweepObjective::kInscribed), 4u);
  // A brute-force check of the definition on the same set.
  for (std::size_t a = 0; a < rs.size(); ++a) {
    bool dominated = false;
    for (std::size_t b = 0; b < rs.size(); ++b) {
      dominated |= b != a && rs[b].cost <= rs[a].cost && rs[b].inscribed_worst_m >= rs[a].inscribed_worst_m &&
                   (rs[b].cost < rs[a].cost || rs[b].inscribed_worst_m > rs[a].inscribed_worst_m);
    }
    EXPECT_EQ(!dominated, std::find(front.begin(), front.end(), a) != front.end()) << a;
  }
}

TEST(SweepShards, ParseAndShareOutEveryCandidateOnce) {
  EXPECT_EQ(parse_shard("3/8", "--shard").k, 3);
  EXPECT_THROW(parse_shard("0/8", "--shard"), SweepError);
  EXPECT_THROW(parse_shard("9/8", "--shard"), SweepError);
  EXPECT_THROW(parse_shard("3", "--shard"), SweepError);
  EXPECT_THROW(parse_shard("3/x", "--shard"), SweepError);
  DesignSweep sweep;
  sweep.candidates.resize(10);
  std::vector<int> seen(10, 0);
  for (int k = 1; k <= 3; ++k) {
    for (const auto c : shard_candidates(sweep, {k, 3})) ++seen[c];
  }
  EXPECT_EQ(seen, std::vector<int>(10, 1));
  EXPECT_EQ(shard_file_name({3, 8}), "shard-0003-of-0008.json");
}

}  // namespace
}  // namespace dockplan::planner
