#include "dockplan/planner/analysis_cache.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace dockplan::planner {
namespace {

namespace fs = std::filesystem;

// A private copy of the reference model to edit.
class AnalysisCacheTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("dockplan_cache_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const char* name : {"reference_5dof.urdf", "reference_5dof.joint_limits.yaml"}) {
      fs::copy_file(fs::path(DOCKPLAN_SOURCE_DIR) / "models" / name, dir_ / name);
    }
    fs::copy_file(fs::path(DOCKPLAN_SOURCE_DIR) / "models/studies/quick.yaml", dir_ / "quick.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string key() const {
    return analysis_cache_key(find_model_files(dir_ / "reference_5dof.urdf"), load_study(dir_ / "quick.yaml"), {});
  }
  void append(const char* name, const std::string& text) const {
    std::ofstream out(dir_ / name, std::ios::app);
    out << text;
  }

  fs::path dir_;
};

TEST_F(AnalysisCacheTest, KeyIsStableAndIgnoresThreads) {
  const std::string first = key();
  EXPECT_EQ(first.size(), 64u);
  EXPECT_EQ(first, key());
  AnalysisOptions threads;
  threads.threads = 7;
  EXPECT_EQ(first, analysis_cache_key(find_model_files(dir_ / "reference_5dof.urdf"), load_study(dir_ / "quick.yaml"), threads));
  append("quick.yaml", "\n# a comment changes nothing the study means\n");
  EXPECT_EQ(first, key());
}

TEST_F(AnalysisCacheTest, KeyChangesWithTheUrdf) {
  const std::string before = key();
  append("reference_5dof.urdf", "<!-- edited -->\n");
  EXPECT_NE(before, key());
}

TEST_F(AnalysisCacheTest, KeyChangesWithTheLimits) {
  const std::string before = key();
  std::string text;
  {
    std::ifstream in(dir_ / "reference_5dof.joint_limits.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("max_acceleration: 2.0"), 21, "max_acceleration: 1.5");
  std::ofstream(dir_ / "reference_5dof.joint_limits.yaml") << text;
  EXPECT_NE(before, key());
}

TEST_F(AnalysisCacheTest, KeyChangesWithTheStudy) {
  const std::string before = key();
  std::string text;
  {
    std::ifstream in(dir_ / "quick.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("v_th_mps: 0.15"), 14, "v_th_mps: 0.16");
  std::ofstream(dir_ / "quick.yaml") << text;
  EXPECT_NE(before, key());
}

TEST_F(AnalysisCacheTest, StoreThenRestore) {
  const AnalysisCache cache(dir_ / "cache");
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "analysis.json") << "{\"x\":1}";
  std::ofstream(out / "summary.txt") << "table";
  EXPECT_FALSE(cache.restore("k1", dir_ / "again"));
  ASSERT_TRUE(cache.store("k1", out, {"analysis.json", "summary.txt"}));
  ASSERT_TRUE(cache.restore("k1", dir_ / "again"));
  std::ifstream in(dir_ / "again" / "summary.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "table");
  EXPECT_FALSE(cache.restore("k2", dir_ / "other"));
}

TEST_F(AnalysisCacheTest, ManifestNamesOutsideTheFolderAreRefused) {
  // A crafted entry: its manifest names ../escape.txt, a real file beside the cache folder.
  const AnalysisCache cache(dir_ / "cache");
  fs::create_directories(dir_ / "cache" / "k1");
  std::ofstream(dir_ / "cache" / "escape.txt") << "not a result";
  std::ofstream(dir_ / "cache" / "k1" / "files.txt") << "../escape.txt\n";
  const fs::path out = dir_ / "out" / "run";
  EXPECT_FALSE(cache.restore("k1", out));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "escape.txt"));  // restore wrote outside out
  EXPECT_FALSE(fs::exists(dir_ / "cache" / "k1"));        // the corrupt entry is gone
  fs::create_directories(dir_ / "cache" / "k3");
  std::ofstream(dir_ / "cache" / "k3" / "files.txt") << sha256_hex("not a result") << " ../escape.txt\n";
  EXPECT_FALSE(cache.restore("k3", out));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "escape.txt"));
  EXPECT_FALSE(cache.restore("../cache", out));  // keys are names too
  fs::create_directories(dir_ / "src");
  std::ofstream(dir_ / "src" / "a.txt") << "a";
  EXPECT_FALSE(cache.store("k2", dir_ / "src", {"../src/a.txt"}));
  EXPECT_FALSE(cache.store("k2", dir_ / "src", {"files.txt"}));
}

TEST_F(AnalysisCacheTest, CorruptedEntryIsAMissAndIsStoredAgain) {
  const AnalysisCache cache(dir_ / "cache");
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "analysis.json") << "{\"x\":1}";
  ASSERT_TRUE(cache.store("k1", out, {"analysis.json"}));
  std::ofstream(dir_ / "cache" / "k1" / "analysis.json") << "{\"x\":2";  // truncated, altered
  EXPECT_FALSE(cache.restore("k1", dir_ / "again"));
  EXPECT_FALSE(fs::exists(dir_ / "again" / "analysis.json"));
  ASSERT_TRUE(cache.store("k1", out, {"analysis.json"}));
  ASSERT_TRUE(cache.restore("k1", dir_ / "again"));
  std::ifstream in(dir_ / "again" / "analysis.json");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "{\"x\":1}");
  // No temporary files are left beside what restore wrote.
  for (const auto& entry : fs::directory_iterator(dir_ / "again")) {
    EXPECT_EQ(entry.path().filename(), "analysis.json");
  }
}

TEST_F(AnalysisCacheTest, AnalysisMustBeForTheModelAndItsLimits) {
  const ModelFiles files = find_model_files(dir_ / "reference_5dof.urdf");
  Analysis analysis;
  analysis.model_name = "reference_5dof";
  analysis.model_sha256 = file_sha256(files.urdf);
  analysis.limits_sha256 = file_sha256(files.joint_limits);
  EXPECT_NO_THROW(check_analysis_model(analysis, files));
  const auto error = [&](const Analysis& a) {
    try {
      check_analysis_model(a, files);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Analysis empty = analysis;
  empty.model_sha256.clear();  // was accepted unchecked
  EXPECT_NE(error(empty).find("empty model.sha256"), std::string::npos) << error(empty);
  Analysis other_limits = analysis;
  other_limits.limits_sha256 = std::string(64, 'c');  // only the URDF hash was compared
  EXPECT_NE(error(other_limits).find("model.limits_sha256 'cccc"), std::string::npos) << error(other_limits);
  append("reference_5dof.joint_limits.yaml", "\n# edited\n");
  EXPECT_NE(error(analysis).find("limits_sha256"), std::string::npos);
  Analysis other_model = analysis;
  other_model.model_sha256 = std::string(64, 'b');
  EXPECT_NE(error(other_model).find("model.sha256 bbbb"), std::string::npos) << error(other_model);
}

TEST(AnalysisCacheRoot, FollowsXdgCacheHome) {
  ::setenv("XDG_CACHE_HOME", "/tmp/xdg-test", 1);
  EXPECT_EQ(AnalysisCache::default_root(), fs::path("/tmp/xdg-test/dockplan"));
  ::unsetenv("XDG_CACHE_HOME");
  ::setenv("HOME", "/home/someone", 1);
  EXPECT_EQ(AnalysisCache::default_root(), fs::path("/home/someone/.cache/dockplan"));
}

// A private copy of the vendor-style model whose collision geometry is package:// meshes.
class MeshCacheKeyTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("dockplan_mesh_key_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::remove_all(dir_);
    fs::copy(fs::path(DOCKPLAN_SOURCE_DIR) / "tests/data/vendor", dir_, fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string key(bool collision = true, bool with_packages = true) const {
    ModelFiles files = find_model_files(dir_ / "vendor_6dof.urdf");
    if (with_packages) files.package_paths.push_back(dir_ / "packages");
    Study study = load_study(dir_ / "vendor_6dof.study.yaml");
    study.collision_checking = collision;
    return analysis_cache_key(files, study, {});
  }
  fs::path mesh(const char* name) const {
    return dir_ / "packages/vendor_6dof_description/meshes/collision" / name;
  }

  fs::path dir_;
};

TEST_F(MeshCacheKeyTest, AChangedMeshChangesTheKey) {
  const std::string before = key();
  EXPECT_EQ(before, key());
  std::ofstream(mesh("upper_arm.stl"), std::ios::app | std::ios::binary) << " ";
  EXPECT_NE(before, key());
}

TEST_F(MeshCacheKeyTest, AMeshAppearingOrAnotherPackagePathChangesTheKey) {
  const std::string before = key();
  // forearm.stl is absent (a capsule stands in); once it exists, the model is another.
  fs::copy_file(mesh("upper_arm.stl"), mesh("forearm.stl"));
  const std::string with_forearm = key();
  EXPECT_NE(before, with_forearm);
  // Without --package-path no mesh resolves: capsules everywhere.
  EXPECT_NE(with_forearm, key(true, false));
}

TEST_F(MeshCacheKeyTest, MeshesDoNotEnterWithoutCollisionChecking) {
  const std::string before = key(false);
  std::ofstream(mesh("upper_arm.stl"), std::ios::app | std::ios::binary) << " ";
  EXPECT_EQ(before, key(false));
  EXPECT_EQ(before, key(false, false));
}

TEST(Sha256, KnownDigest) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace dockplan::planner
