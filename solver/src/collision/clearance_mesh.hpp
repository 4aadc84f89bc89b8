#pragma once
// Private to the clearance model: mesh collision geometry (assimp reads the file, FCL holds it as a
// BVH model) and where a URDF's mesh file names point.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "collision/clearance_body.hpp"

namespace dockplan::solver {

/// The file a URDF `<mesh filename>` names: `package://NAME/rest` under the package folders (see
/// ClearanceOptions::package_paths), `file:///abs`, or a path relative to the URDF's folder.
/// Nothing when no candidate exists; *tried receives every candidate looked at.
std::optional<std::filesystem::path> resolve_mesh(const std::string& filename,
                                                  const std::filesystem::path& urdf,
                                                  const std::vector<std::filesystem::path>& package_paths,
                                                  std::vector<std::filesystem::path>* tried);

/// A mesh body: the triangles of file scaled by scale, in a frame C centred on their bounding
/// capsule (C's z along the vertices' principal axis). X_MC, the pose of C in the mesh's own frame,
/// goes into the body's placement. Throws ModelError naming the link and the file when the file
/// cannot be read or holds no triangle.
struct MeshBody {
  CollisionBody body;
  Eigen::Isometry3d X_MC = Eigen::Isometry3d::Identity();
};
MeshBody load_mesh_body(const std::string& link, const std::filesystem::path& file,
                        const Eigen::Vector3d& scale);

/// A capsule body from segment end a to end b (in the link frame L) with radius r: the body's
/// geometry is the capsule itself. X_LC places it.
MeshBody capsule_body(const std::string& link, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      double radius);

}  // namespace dockplan::solver
