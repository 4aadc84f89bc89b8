#pragma once
// Where the shipped models and studies live, so commands work from any working directory.

#include <cstdlib>
#include <filesystem>
#include <string>

namespace dockplan::apps {

/// The models/ folder: $DOCKPLAN_MODELS_DIR when set, else the source tree's models/.
inline std::filesystem::path models_dir() {
  if (const char* env = std::getenv("DOCKPLAN_MODELS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return DOCKPLAN_MODELS_DIR;
}

/// The reference arm, the default --model of every command.
inline std::string default_model() { return (models_dir() / "reference_5dof.urdf").string(); }

/// A shipped study by name ("quick", "reference").
inline std::string default_study(const std::string& name) {
  return (models_dir() / "studies" / (name + ".yaml")).string();
}

}  // namespace dockplan::apps
