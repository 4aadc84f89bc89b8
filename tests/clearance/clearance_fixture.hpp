#pragma once
// The reference arm's clearance model, and scratch copies of the model files for error cases.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dockplan/solver/collision/clearance.hpp"

namespace dockplan::testing {

inline std::filesystem::path model_dir() {
  return std::filesystem::path(DOCKPLAN_SOURCE_DIR) / "models";
}
inline std::filesystem::path reference_urdf() { return model_dir() / "reference_5dof.urdf"; }

inline const solver::KinematicChain& reference_chain() {
  static const solver::KinematicChain chain = solver::KinematicChain::FromUrdfFile(reference_urdf());
  return chain;
}
inline const solver::ClearanceModel& reference_clearance() {
  static const solver::ClearanceModel model =
      solver::ClearanceModel::Load(reference_chain(), reference_urdf());
  return model;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

/// A fresh directory holding reference_5dof.urdf and its joint limits, without the SRDF.
inline std::filesystem::path scratch_model_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
      ("dockplan_clearance_" + std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(reference_urdf(), dir / "reference_5dof.urdf");
  std::filesystem::copy_file(model_dir() / "reference_5dof.joint_limits.yaml",
                             dir / "reference_5dof.joint_limits.yaml");
  return dir;
}

/// The distance of the checked pair (link_a, link_b) in either order; NaN when it is not checked.
inline double pair_distance(const solver::ClearanceModel& model,
                            const std::vector<solver::PairDistance>& all, const std::string& x,
                            const std::string& y) {
  for (const solver::PairDistance& d : all) {
    const solver::CheckedPair& p = model.pairs()[static_cast<std::size_t>(d.pair)];
    if ((p.link_a == x && p.link_b == y) || (p.link_a == y && p.link_b == x)) return d.distance_m;
  }
  return std::nan("");
}

/// Uniform random configurations within the reference arm's joint limits, fixed seed.
inline std::vector<solver::JointVector> random_configurations(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  const solver::KinematicChain& chain = reference_chain();
  std::vector<solver::JointVector> out;
  for (int k = 0; k < count; ++k) {
    solver::JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      q[i] = std::uniform_real_distribution<double>(chain.joint(i).limits.lower,
                                                    chain.joint(i).limits.upper)(rng);
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace dockplan::testing
