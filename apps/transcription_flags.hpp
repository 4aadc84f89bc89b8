#pragma once
// The transcription flags the motion commands share: --segments, --mesh, --formulation. They
// fill a solver::TimeOptimalOptions.

#include <string>

#include <CLI/CLI.hpp>

#include "dockplan/solver/motion/time_optimal_motion.hpp"

namespace dockplan::apps {

/// The flags as parsed (CLI11 checks mesh and formulation against their names).
struct TranscriptionFlags {
  int segments = solver::TimeOptimalOptions{}.segments;
  std::string mesh = "aligned";
  std::string formulation = "condensed";

  solver::TimeOptimalOptions options() const {
    solver::TimeOptimalOptions options;
    options.segments = segments;
    options.mesh = mesh == "uniform" ? solver::MeshPolicy::kUniform : solver::MeshPolicy::kProfileAligned;
    options.formulation =
        formulation == "full-state" ? solver::Formulation::kFullState : solver::Formulation::kCondensed;
    return options;
  }
};

inline void add_transcription_flags(CLI::App* sub, TranscriptionFlags* flags) {
  sub->add_option("--segments", flags->segments, "Transcription segments")->capture_default_str();
  sub->add_option("--mesh", flags->mesh, "Knots: aligned (to the analytic profile) or uniform")
      ->check(CLI::IsMember({"aligned", "uniform"}))
      ->capture_default_str();
  sub->add_option("--formulation", flags->formulation,
                  "Transcription variables: condensed (T and accelerations) or full-state")
      ->check(CLI::IsMember({"condensed", "full-state"}))
      ->capture_default_str();
}

}  // namespace dockplan::apps
