// analysis.json: read_analysis_json (format, fields, sizes, ranges, the embedded study).
#include <sstream>

#include "dockplan/planner/analysis_files.hpp"
#include "fuzz_input.hpp"
#include "fuzz_targets.hpp"

namespace dockplan::fuzz {

int analysis_json(const std::uint8_t* data, std::size_t size) {
  return expect_only<planner::AnalysisFileError>("analysis_json", [&] {
    std::istringstream in(as_text(data, size));
    (void)planner::read_analysis_json(in, "fuzz.json");
  });
}

}  // namespace dockplan::fuzz
