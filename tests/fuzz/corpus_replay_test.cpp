// Every file of tests/fuzz/corpus/<target>/ (the seeds, and every input that once crashed a
// target, kept as a regression) through its fuzz target, in the normal build: a target that
// aborts or lets an undocumented exception escape fails here as it would under libFuzzer.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_targets.hpp"

namespace dockplan::fuzz {
namespace {

namespace fs = std::filesystem;

using Target = int (*)(const std::uint8_t*, std::size_t);

struct Case {
  const char* name;
  Target target;
};

class CorpusReplay : public ::testing::TestWithParam<Case> {};

TEST_P(CorpusReplay, EveryCorpusFileIsAnsweredWithoutACrash) {
  const fs::path dir = fs::path(DOCKPLAN_SOURCE_DIR) / "tests/fuzz/corpus" / GetParam().name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no seeds in " << dir;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(file.string());
    EXPECT_EQ(GetParam().target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, CorpusReplay,
                         ::testing::Values(Case{"urdf", urdf}, Case{"joint_limits", joint_limits},
                                           Case{"srdf", srdf}, Case{"study", study},
                                           Case{"scenario", scenario},
                                           Case{"analysis_json", analysis_json},
                                           Case{"dds_samples", dds_samples}),
                         [](const ::testing::TestParamInfo<Case>& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace dockplan::fuzz
