// The analysis step `dockplan analyze` and `dockplan serve` share: computed and stored, then
// restored and read back; a cache entry that does not read is recomputed and replaced.

#include "dockplan/planner/cached_analysis.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dockplan/planner/analysis_files.hpp"

namespace dockplan::planner {
namespace {

namespace fs = std::filesystem;

class CachedAnalysisTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("dockplan_cached_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const char* name : {"reference_5dof.urdf", "reference_5dof.joint_limits.yaml"}) {
      fs::copy_file(fs::path(DOCKPLAN_SOURCE_DIR) / "models" / name, dir_ / name);
    }
    files_ = find_model_files(dir_ / "reference_5dof.urdf");
  }
  void TearDown() override { fs::remove_all(dir_); }

  const solver::KinematicChain& chain() const {
    static const auto c = solver::KinematicChain::FromUrdfFile(DOCKPLAN_SOURCE_DIR "/models/reference_5dof.urdf");
    return c;
  }
  static Study study() {
    return parse_study(R"(
name: cached
directions: {heading_deg: [180], pitch_deg: [0]}
grid: {extent_m: 0.3, step_m: 0.1}
d_th_m: 0.15
v_th_mps: 0.1
)", "cached.yaml");
  }
  static std::string text(const Analysis& a) {
    std::ostringstream out;
    write_analysis_json(a, out);
    return out.str();
  }

  fs::path dir_;
  ModelFiles files_;
};

TEST_F(CachedAnalysisTest, ComputesStoresThenRestoresTheSameAnalysis) {
  const AnalysisCache cache(dir_ / "cache");
  CachedAnalysisOutcome first;
  const Analysis computed = analyze_cached(chain(), files_, study(), {}, &cache, dir_ / "out1", &first);
  EXPECT_FALSE(first.restored);
  EXPECT_TRUE(first.stored);
  EXPECT_EQ(first.key, analysis_cache_key(files_, study(), {}));
  EXPECT_EQ(computed.model_sha256, file_sha256(files_.urdf));
  EXPECT_EQ(computed.limits_sha256, file_sha256(files_.joint_limits));
  EXPECT_TRUE(fs::exists(dir_ / "out1" / "analysis.json"));
  EXPECT_TRUE(fs::exists(dir_ / "out1" / "summary.txt"));

  CachedAnalysisOutcome second;
  const Analysis restored = analyze_cached(chain(), files_, study(), {}, &cache, dir_ / "out2", &second);
  EXPECT_TRUE(second.restored);
  EXPECT_TRUE(second.rejected_entry.empty());
  EXPECT_EQ(text(restored), text(computed));
  EXPECT_TRUE(fs::exists(dir_ / "out2" / "summary.txt"));
}

TEST_F(CachedAnalysisTest, WithoutACacheItAlwaysComputes) {
  CachedAnalysisOutcome outcome;
  const Analysis a = analyze_cached(chain(), files_, study(), {}, nullptr, dir_ / "out", &outcome);
  EXPECT_FALSE(outcome.restored);
  EXPECT_FALSE(outcome.stored);
  EXPECT_EQ(a.directions.size(), 1u);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "analysis.json"));
}

// An entry whose files match their manifest but whose analysis.json does not read (written by
// another build, or crafted together with its manifest) is recomputed and replaced.
TEST_F(CachedAnalysisTest, AnEntryThatDoesNotReadIsRecomputed) {
  const AnalysisCache cache(dir_ / "cache");
  CachedAnalysisOutcome first;
  const Analysis computed = analyze_cached(chain(), files_, study(), {}, &cache, dir_ / "out1", &first);
  const fs::path entry = cache.root() / first.key;
  {
    std::ofstream(entry / "analysis.json", std::ios::trunc) << "{\"format\": \"dockplan.analysis/1\"}\n";
    std::ofstream manifest(entry / "files.txt", std::ios::trunc);
    for (const auto& item : fs::directory_iterator(entry)) {
      const std::string name = item.path().filename().string();
      if (name != "files.txt") manifest << file_sha256(item.path()) << " " << name << "\n";
    }
  }
  CachedAnalysisOutcome second;
  const Analysis again = analyze_cached(chain(), files_, study(), {}, &cache, dir_ / "out2", &second);
  EXPECT_FALSE(second.restored);
  EXPECT_NE(second.rejected_entry.find("analysis.json: model: missing"), std::string::npos) << second.rejected_entry;
  EXPECT_TRUE(second.stored);
  EXPECT_EQ(text(again), text(computed));
  CachedAnalysisOutcome third;
  analyze_cached(chain(), files_, study(), {}, &cache, dir_ / "out3", &third);
  EXPECT_TRUE(third.restored);
}

}  // namespace
}  // namespace dockplan::planner
