#pragma once
// The mesh files a URDF's collision geometry names and where they resolve: what a result computed
// with ClearanceModel depends on besides the URDF itself (a cache key needs their bytes).

#include <filesystem>
#include <string>
#include <vector>

namespace dockplan::solver {

/// One `<collision><geometry><mesh filename>` of a link.
struct CollisionMeshSource {
  std::string link;
  std::string filename;        ///< as the URDF writes it (package://..., file://..., relative)
  std::filesystem::path file;  ///< the file ClearanceModel::Load reads; empty when none is found
                               ///< (the link is then approximated by its bounding capsule)
};

/// Every collision mesh of every link of urdf, by link name, resolved as ClearanceModel::Load
/// resolves them with package_paths. Empty when the URDF names none (or does not parse: loading
/// the chain reports that).
std::vector<CollisionMeshSource> collision_mesh_sources(const std::filesystem::path& urdf,
                                                        const std::vector<std::filesystem::path>& package_paths);

}  // namespace dockplan::solver
