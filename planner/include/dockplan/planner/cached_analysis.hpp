#pragma once
// The analysis step of `dockplan analyze` and `dockplan serve`: the result files of a study on a
// model, restored from the cache when it holds them, else computed and stored there.

#include <filesystem>
#include <string>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/analysis_cache.hpp"
#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/study.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {

/// Where the result of analyze_cached() came from.
struct CachedAnalysisOutcome {
  std::string key;           ///< analysis_cache_key() of the inputs
  bool restored = false;     ///< the files came from the cache
  /// The cache held an entry for the key that could not be used (its analysis.json did not read
  /// or was for other model files): why; the result was computed again and stored over it.
  std::string rejected_entry;
  bool stored = false;       ///< a computed result was written to the cache
};

/// The analysis of study on chain (loaded from model.urdf), its files (write_analysis_files) in
/// out_dir. With a cache: an entry for analysis_cache_key(model, study, options) is restored
/// into out_dir and its analysis.json read back (read_analysis_file validates it) and checked
/// against the model files (check_analysis_model); an entry that fails either is recomputed.
/// A computed result gets the model's hashes and is stored in the cache; a cache that cannot be
/// written is reported in outcome, never thrown. Without a cache (nullptr) the result is always
/// computed. The clearance model (model.urdf, model.srdf) is loaded only when the study checks
/// collisions and the result is computed. Throws what loading and analyze() throw.
Analysis analyze_cached(const solver::KinematicChain& chain, const ModelFiles& model, const Study& study,
                        const AnalysisOptions& options, const AnalysisCache* cache,
                        const std::filesystem::path& out_dir, CachedAnalysisOutcome* outcome = nullptr);

}  // namespace dockplan::planner
