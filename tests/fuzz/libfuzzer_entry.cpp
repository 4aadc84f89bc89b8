// libFuzzer's entry for one target: DOCKPLAN_FUZZ_TARGET names it (tests/fuzz/CMakeLists.txt).
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return dockplan::fuzz::DOCKPLAN_FUZZ_TARGET(data, size);
}
