// `dockplan sim` on the short lab scenario, as a new user runs it: docks, no limit violations, and
// writes its log, summary and figure. Real participants on loopback, in its own test domain.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../transport/test_domain.hpp"

namespace dockplan {
namespace {

std::pair<std::string, int> run(const std::string& args) {
  FILE* pipe = popen((std::string(DOCKPLAN_EXECUTABLE) + " " + args + " 2>/dev/null").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {output, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

TEST(SimProcess, ShortScenarioDocksWithoutLimitViolations) {
  const auto out = std::filesystem::temp_directory_path() / ("dockplan-sim-test-" + std::to_string(::getpid()));
  const auto [stdout_text, code] =
      run("sim " + std::string(DOCKPLAN_SOURCE_DIR) + "/models/scenarios/hitl_short.yaml --realtime off --json --out " +
          out.string() + " --domain " + std::to_string(testing::claim_test_domain()));
  ASSERT_EQ(code, 0) << stdout_text;
  const auto summary = nlohmann::json::parse(stdout_text);
  EXPECT_TRUE(summary["docked"].get<bool>()) << summary.dump();
  EXPECT_EQ(summary["phase"], "DOCKED");
  EXPECT_EQ(summary["limit_violations"].get<int>(), 0);
  EXPECT_GT(summary["time_to_capture_s"].get<double>(), 1.0);
  EXPECT_GT(summary["tracking_mae_m"].get<double>(), 0.0);  // measured, not a placeholder
  EXPECT_LT(summary["tracking_mae_m"].get<double>(), 0.15);
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(out / "summary.json")), summary);
  std::ifstream csv(out / "log.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,phase,truth_x_m", 0), 0u) << header;
  EXPECT_TRUE(std::filesystem::file_size(out / "tracking.svg") > 1000);
  std::filesystem::remove_all(out);
}

TEST(SimProcess, BadScenarioIsRefusedByName) {
  const auto dir = std::filesystem::temp_directory_path() / ("dockplan-sim-bad-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "path: {heading_deg: 180, approach_speed: 0.1}\n";
  FILE* pipe = popen((std::string(DOCKPLAN_EXECUTABLE) + " sim " + (dir / "bad.yaml").string() + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(output.find("bad.yaml: path.approach_speed: unknown key"), std::string::npos) << output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dockplan
