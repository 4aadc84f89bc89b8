#include "dockplan/planner/cached_analysis.hpp"

#include <optional>
#include <stdexcept>

#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/solver/collision/clearance.hpp"

namespace dockplan::planner {

Analysis analyze_cached(const solver::KinematicChain& chain, const ModelFiles& model, const Study& study,
                        const AnalysisOptions& options, const AnalysisCache* cache,
                        const std::filesystem::path& out_dir, CachedAnalysisOutcome* outcome) {
  CachedAnalysisOutcome local;
  CachedAnalysisOutcome& out = outcome != nullptr ? *outcome : local;
  out = {};
  out.key = analysis_cache_key(model, study, options);
  if (cache != nullptr && cache->restore(out.key, out_dir)) {
    // The cache checked its files' hashes; what they say is checked like any analysis.json.
    try {
      Analysis analysis = read_analysis_file(out_dir / "analysis.json");
      check_analysis_model(analysis, model);
      out.restored = true;
      return analysis;
    } catch (const std::runtime_error& e) {
      out.rejected_entry = e.what();
    }
  }
  std::optional<solver::ClearanceModel> clearance;
  if (study.collision_checking) clearance = solver::ClearanceModel::Load(chain, model.urdf, model.srdf);
  Analysis analysis = analyze(chain, clearance ? &*clearance : nullptr, study, options);
  analysis.model_sha256 = file_sha256(model.urdf);
  analysis.limits_sha256 = model.joint_limits.empty() ? "" : file_sha256(model.joint_limits);
  const auto names = write_analysis_files(analysis, out_dir);
  if (cache != nullptr) out.stored = cache->store(out.key, out_dir, names);
  return analysis;
}

}  // namespace dockplan::planner
