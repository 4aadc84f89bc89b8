#pragma once
// The flags every command that loads an arm shares: the URDF, its root and tip links, where its
// meshes are. One place, so that `ik`, `analyze`, `motion`, `serve`, ... accept a vendor's URDF
// the same way.

#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "model_paths.hpp"

namespace dockplan::apps {

struct ModelFlags {
  std::string model = default_model();
  std::string root;
  std::string tip;
  std::vector<std::string> package_paths;

  /// Flags whose default --model is another URDF than the reference arm.
  static ModelFlags defaulting_to(std::string urdf) {
    ModelFlags flags;
    flags.model = std::move(urdf);
    return flags;
  }

  /// --root/--tip when given, else the study's root_link/tip_link (empty: the URDF's defaults).
  /// Throws when a flag and the study name different links.
  solver::ChainOptions chain_options(const std::string& study_root = {}, const std::string& study_tip = {}) const {
    const auto pick = [](const std::string& flag, const std::string& study, const char* name, const char* key) {
      if (!flag.empty() && !study.empty() && flag != study) {
        throw std::invalid_argument(std::string(name) + " " + flag + " and the study's " + key + " '" + study +
                                    "' differ: give one");
      }
      return flag.empty() ? study : flag;
    };
    solver::ChainOptions options;
    options.root_link = pick(root, study_root, "--root", "root_link");
    options.tip_link = pick(tip, study_tip, "--tip", "tip_link");
    return options;
  }

  solver::KinematicChain chain(const std::string& study_root = {}, const std::string& study_tip = {}) const {
    return solver::KinematicChain::FromUrdfFile(model, chain_options(study_root, study_tip));
  }

  /// The arm's collision model (SRDF beside the URDF, meshes under --package-path); what it
  /// approximated goes to stderr, prefixed with the command's name.
  solver::ClearanceModel clearance(const solver::KinematicChain& chain, const std::string& command) const {
    solver::ClearanceOptions options;
    for (const auto& dir : package_paths) options.package_paths.emplace_back(dir);
    solver::ClearanceModel model_ = solver::ClearanceModel::Load(chain, model, options);
    for (const std::string& line : model_.warnings()) std::cerr << "dockplan " << command << ": warning: " << line << "\n";
    return model_;
  }
};

/// The DS reference link of a command without a study: the flag when given, else base_link when
/// it is fixed to the chain's root (the study default), else the chain's root link.
inline std::string reference_link_or_default(const solver::KinematicChain& chain, const std::string& flag) {
  if (!flag.empty()) return flag;
  const solver::ChainLink* base = chain.find_link("base_link");
  return base != nullptr && base->joint < 0 ? "base_link" : chain.root_link();
}

/// Adds --model (unless with_model is false: a command that takes the URDF as a positional
/// argument adds it itself), --root, --tip and --package-path to sub.
inline void add_model_flags(CLI::App* sub, ModelFlags* flags, const std::string& model_help, bool with_model = true) {
  if (with_model) sub->add_option("--model", flags->model, model_help)->capture_default_str();
  sub->add_option("--root", flags->root, "Root link of the chain (default: the URDF's root link)");
  sub->add_option("--tip", flags->tip, "Tip link, the TCP (default: the only leaf link below the root)");
  sub->add_option("--package-path", flags->package_paths,
                  "Folder where package://NAME/... meshes are found (DIR/NAME/..., repeatable)");
}

}  // namespace dockplan::apps
