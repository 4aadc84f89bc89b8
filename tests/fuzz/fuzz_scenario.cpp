// Lab scenario YAML: LoadScenario (every field checked, ConfigError naming it).
#include "dockplan/hardware/config_error.hpp"
#include "dockplan/hardware/scenario.hpp"
#include "fuzz_input.hpp"
#include "fuzz_targets.hpp"

namespace dockplan::fuzz {

int scenario(const std::uint8_t* data, std::size_t size) {
  const auto file = write_input(data, size, "fuzz_scenario.yaml");
  return expect_only<hardware::ConfigError>("scenario", [&] {
    const hardware::Scenario s = hardware::LoadScenario(file);
    hardware::Validate(s);
  });
}

}  // namespace dockplan::fuzz
