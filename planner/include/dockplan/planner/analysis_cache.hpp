#pragma once
// A content-addressed cache of analysis results: a second run with the same
// model (URDF, limits, SRDF), study and result-changing options reuses the files of the first.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/planner/study.hpp"

namespace dockplan::planner {

/// The files a model is made of. joint_limits and srdf are empty when the model has none.
struct ModelFiles {
  std::filesystem::path urdf;
  std::filesystem::path joint_limits;  ///< solver::find_joint_limits_yaml(urdf)
  std::filesystem::path srdf;          ///< <stem>.srdf beside the URDF, when it exists
  /// Where `package://` meshes are looked for (solver::ClearanceOptions::package_paths) [none].
  std::vector<std::filesystem::path> package_paths;
};

/// The model files that belong to urdf. Throws std::runtime_error when urdf does not exist.
ModelFiles find_model_files(const std::filesystem::path& urdf);

/// SHA-256 (OpenSSL) of bytes, lower-case hex.
std::string sha256_hex(std::string_view bytes);
/// SHA-256 of a file's bytes; throws std::runtime_error naming the file when it cannot be read.
std::string file_sha256(const std::filesystem::path& path);

/// Hash of everything an analysis result depends on: the bytes of every model file, the study in
/// its canonical SI form (study_to_json), the options that change results (seed spacing,
/// sweeps) and the algorithm's version; with collision checking also every collision mesh, the
/// file package_paths resolve it to and its bytes (or that it was not found). Thread count and
/// progress do not enter.
std::string analysis_cache_key(const ModelFiles& model, const Study& study, const AnalysisOptions& options);

/// Checks that analysis (read from analysis.json) was computed for these model files: its URDF
/// hash must be present and equal the URDF's, and its limits hash must equal the limits file's
/// (empty exactly when the model has no joint_limits.yaml). Throws std::runtime_error naming the
/// field and both hashes: a service must not answer from another model's analysis.
void check_analysis_model(const Analysis& analysis, const ModelFiles& model);

/// Cached result files, one folder per key under root.
class AnalysisCache {
 public:
  /// root [default_root()].
  explicit AnalysisCache(std::filesystem::path root = default_root());
  /// $XDG_CACHE_HOME/dockplan, else $HOME/.cache/dockplan, else ./.dockplan-cache.
  static std::filesystem::path default_root();

  const std::filesystem::path& root() const { return root_; }
  /// Copies the files cached under key into out_dir (each through a temporary file renamed into
  /// place); false (and nothing copied) on a miss. An entry whose manifest names a file outside
  /// its folder (anything but a plain file name) or whose files no longer match their recorded
  /// SHA-256 is corrupt: a miss, and removed so that the result is recomputed and stored again.
  bool restore(const std::string& key, const std::filesystem::path& out_dir) const;
  /// Copies names (plain file names, else false) from out_dir into the cache under key, with
  /// their SHA-256 in the manifest (atomically: a folder renamed into place). Failures to write the cache are reported by the return value, never thrown: a
  /// cache is an optimisation.
  bool store(const std::string& key, const std::filesystem::path& out_dir, const std::vector<std::string>& names) const;

 private:
  std::filesystem::path root_;
};

}  // namespace dockplan::planner
