#include "dockplan/planner/analysis_cache.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>
#include <openssl/evp.h>
#include <unistd.h>

#include "dockplan/planner/analysis_files.hpp"
#include "dockplan/solver/collision/mesh_sources.hpp"
#include "dockplan/solver/kinematics/joint_limits_yaml.hpp"
#include "atomic_file.hpp"

namespace dockplan::planner {
namespace {

// Bump when the analysis computes something different from the same inputs.
constexpr const char* kAlgorithmVersion = "dockplan-analysis-algorithm-2";
constexpr const char* kManifest = "files.txt";

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// What the clearance model reads besides the URDF: each collision mesh, the file --package-path
// resolves it to and that file's bytes, or that none was found (a bounding capsule stands in).
nlohmann::json collision_meshes(const ModelFiles& model) {
  nlohmann::json meshes = nlohmann::json::array();
  for (const auto& mesh : solver::collision_mesh_sources(model.urdf, model.package_paths)) {
    const bool found = !mesh.file.empty();
    meshes.push_back({{"link", mesh.link},
                      {"filename", mesh.filename},
                      {"file", found ? std::filesystem::absolute(mesh.file).lexically_normal().string() : ""},
                      {"sha256", found ? file_sha256(mesh.file) : ""}});
  }
  return meshes;
}

}  // namespace

ModelFiles find_model_files(const std::filesystem::path& urdf) {
  if (!std::filesystem::is_regular_file(urdf)) throw std::runtime_error(urdf.string() + ": no such file");
  ModelFiles files;
  files.urdf = urdf;
  if (auto limits = solver::find_joint_limits_yaml(urdf)) files.joint_limits = *limits;
  auto srdf = urdf;
  srdf.replace_extension(".srdf");
  if (std::filesystem::is_regular_file(srdf)) files.srdf = srdf;
  return files;
}

std::string sha256_hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int k = 0; k < length; ++k) {
    hex += kHex[digest[k] >> 4];
    hex += kHex[digest[k] & 15];
  }
  return hex;
}

std::string file_sha256(const std::filesystem::path& path) { return sha256_hex(read_bytes(path)); }

std::string analysis_cache_key(const ModelFiles& model, const Study& study, const AnalysisOptions& options) {
  const nlohmann::json inputs = {
      {"algorithm", kAlgorithmVersion},
      {"format", kAnalysisFormat},
      {"urdf", file_sha256(model.urdf)},
      {"joint_limits", model.joint_limits.empty() ? "" : file_sha256(model.joint_limits)},
      {"srdf", model.srdf.empty() ? "" : file_sha256(model.srdf)},
      {"study", study_to_json(study)},
      {"pose_search", pose_search_to_json(options.search)}};
  // Meshes matter only to collision checking; without it a mesh edit leaves the result as it is.
  if (study.collision_checking) {
    nlohmann::json with_meshes = inputs;
    with_meshes["collision_meshes"] = collision_meshes(model);
    return sha256_hex(with_meshes.dump());
  }
  return sha256_hex(inputs.dump());
}

void check_analysis_model(const Analysis& analysis, const ModelFiles& model) {
  if (analysis.model_sha256.empty()) {
    throw std::runtime_error("the analysis has an empty model.sha256: it cannot be checked against --model " +
                             model.urdf.string());
  }
  const std::string urdf = file_sha256(model.urdf);
  if (analysis.model_sha256 != urdf) {
    throw std::runtime_error("the analysis is for model " + analysis.model_name + " (model.sha256 " +
                             analysis.model_sha256 + "), but " + model.urdf.string() + " has sha256 " + urdf);
  }
  const std::string limits = model.joint_limits.empty() ? "" : file_sha256(model.joint_limits);
  if (analysis.limits_sha256 != limits) {
    throw std::runtime_error(
        "the analysis was computed with joint limits of model.limits_sha256 '" + analysis.limits_sha256 + "', but " +
        (model.joint_limits.empty() ? model.urdf.string() + " has no joint_limits.yaml"
                                    : model.joint_limits.string() + " has sha256 " + limits));
  }
}

AnalysisCache::AnalysisCache(std::filesystem::path root) : root_(std::move(root)) {}

std::filesystem::path AnalysisCache::default_root() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::filesystem::path(xdg) / "dockplan";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::filesystem::path(home) / ".cache" / "dockplan";
  }
  return ".dockplan-cache";
}

// The manifest lists one cached file a line as "<sha256> <name>". An entry whose manifest does
// not parse, names a file outside its folder, or whose bytes no longer match is a miss and is
// removed, so the caller recomputes and stores it again.
bool AnalysisCache::restore(const std::string& key, const std::filesystem::path& out_dir) const {
  if (!internal::is_plain_file_name(key)) return false;
  const auto folder = root_ / key;
  std::ifstream manifest(folder / kManifest);
  if (!manifest) return false;
  std::vector<std::pair<std::string, std::string>> entries;  // (sha256, name)
  bool sound = true;
  for (std::string line; sound && std::getline(manifest, line);) {
    if (line.empty()) continue;
    const std::size_t space = line.find(' ');
    const std::string hash = space == std::string::npos ? "" : line.substr(0, space);
    const std::string name = space == std::string::npos ? "" : line.substr(space + 1);
    sound = hash.size() == 64 && internal::is_plain_file_name(name) && name != kManifest &&
            std::filesystem::is_regular_file(folder / name) && file_sha256(folder / name) == hash;
    entries.emplace_back(hash, name);
  }
  if (!sound || entries.empty()) {
    std::error_code error;
    std::filesystem::remove_all(folder, error);
    return false;
  }
  std::filesystem::create_directories(out_dir);
  for (const auto& [hash, name] : entries) internal::copy_file_atomically(folder / name, out_dir / name);
  return true;
}

bool AnalysisCache::store(const std::string& key, const std::filesystem::path& out_dir,
                          const std::vector<std::string>& names) const {
  if (!internal::is_plain_file_name(key)) return false;
  for (const auto& name : names) {
    if (!internal::is_plain_file_name(name) || name == kManifest) return false;
  }
  std::error_code error;
  const auto folder = root_ / key;
  const auto staging = root_ / (key + ".tmp-" + std::to_string(::getpid()));
  std::filesystem::remove_all(staging, error);
  std::filesystem::create_directories(staging, error);
  if (error) return false;
  std::ofstream manifest(staging / kManifest);
  try {
    for (const auto& name : names) {
      std::filesystem::copy_file(out_dir / name, staging / name, std::filesystem::copy_options::overwrite_existing, error);
      if (error) break;
      manifest << file_sha256(staging / name) << " " << name << "\n";
    }
  } catch (const std::exception&) {
    error = std::make_error_code(std::errc::io_error);
  }
  manifest.close();
  if (!error && manifest) {
    std::filesystem::remove_all(folder, error);
    std::filesystem::rename(staging, folder, error);
  }
  if (error) std::filesystem::remove_all(staging, error);
  return !error && std::filesystem::exists(folder / kManifest);
}

}  // namespace dockplan::planner
