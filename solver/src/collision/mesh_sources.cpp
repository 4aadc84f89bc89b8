#include "dockplan/solver/collision/mesh_sources.hpp"

#include <urdf_parser/urdf_parser.h>

#include "collision/clearance_mesh.hpp"

namespace dockplan::solver {

std::vector<CollisionMeshSource> collision_mesh_sources(const std::filesystem::path& urdf,
                                                        const std::vector<std::filesystem::path>& package_paths) {
  std::vector<CollisionMeshSource> out;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf.string());
  if (!model) return out;
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  for (const urdf::LinkSharedPtr& link : links) {
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::MESH) continue;
      const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
      std::vector<std::filesystem::path> tried;
      const auto file = resolve_mesh(mesh.filename, urdf, package_paths, &tried);
      out.push_back({link->name, mesh.filename, file.value_or(std::filesystem::path())});
    }
  }
  return out;
}

}  // namespace dockplan::solver
