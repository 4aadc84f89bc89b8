// Mesh collision geometry: assimp reads the triangles, FCL's BVH model (OBBRSS) answers distances,
// and a bounding capsule of the vertices keeps the capsule pre-checks of the clearance model.

#include "collision/clearance_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <Eigen/Eigenvalues>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/math/bv/OBBRSS.h>

#include "dockplan/solver/kinematics/model_error.hpp"

namespace dockplan::solver {

std::optional<std::filesystem::path> resolve_mesh(const std::string& filename,
                                                  const std::filesystem::path& urdf,
                                                  const std::vector<std::filesystem::path>& package_paths,
                                                  std::vector<std::filesystem::path>* tried) {
  std::vector<std::filesystem::path> candidates;
  const std::string package = "package://";
  const std::string file = "file://";
  if (filename.rfind(package, 0) == 0) {
    const std::string rest = filename.substr(package.size());
    const std::size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    for (const std::filesystem::path& dir : package_paths) {
      candidates.push_back(dir / name / inside);
      candidates.push_back(dir / "share" / name / inside);
      if (dir.filename() == name || (dir.filename().empty() && dir.parent_path().filename() == name)) {
        candidates.push_back(dir / inside);
      }
    }
  } else if (filename.rfind(file, 0) == 0) {
    candidates.emplace_back(filename.substr(file.size()));
  } else {
    const std::filesystem::path p(filename);
    candidates.push_back(p.is_absolute() ? p : urdf.parent_path() / p);
  }
  for (const auto& c : candidates) {
    tried->push_back(c);
    if (std::filesystem::is_regular_file(c)) return c;
  }
  return std::nullopt;
}

namespace {

// The capsule along C's z that contains every vertex (coordinates in C): radius from the axis,
// and the shortest segment whose end caps still hold the vertices beyond it.
void bounding_capsule(const std::vector<Eigen::Vector3d>& v, double* radius, double* half_length) {
  double r = 0.0;
  for (const auto& p : v) r = std::max(r, std::hypot(p.x(), p.y()));
  double half = 0.0;
  for (const auto& p : v) {
    const double rho = std::hypot(p.x(), p.y());
    half = std::max(half, std::abs(p.z()) - std::sqrt(std::max(r * r - rho * rho, 0.0)));
  }
  *radius = std::max(r, 1e-6);
  *half_length = half;
}

}  // namespace

MeshBody load_mesh_body(const std::string& link, const std::filesystem::path& file,
                        const Eigen::Vector3d& scale) {
  const auto fail = [&](const std::string& what) -> MeshBody {
    throw ModelError(file.string() + ": link '" + link + "': " + what);
  };
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType);
  if (scene == nullptr) return fail(std::string("cannot read the mesh: ") + importer.GetErrorString());
  std::vector<Eigen::Vector3d> points;
  std::vector<fcl::Triangle> triangles;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const std::size_t base = points.size();
    for (unsigned k = 0; k < mesh->mNumVertices; ++k) {
      const aiVector3D& p = mesh->mVertices[k];
      points.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  if (triangles.empty()) return fail("the mesh has no triangle");
  for (const auto& p : points) {
    if (!p.allFinite()) return fail("the mesh has a vertex that is not finite");
  }

  // C: centred on the vertices, z along their principal axis.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  Eigen::Matrix3d R = eigen.eigenvectors();  // ascending eigenvalues: column 2 is the main axis
  if (R.determinant() < 0.0) R.col(0) = -R.col(0);
  std::vector<Eigen::Vector3d> in_c;
  in_c.reserve(points.size());
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (const auto& p : points) {
    in_c.push_back(R.transpose() * (p - centroid));
    z_lo = std::min(z_lo, in_c.back().z());
    z_hi = std::max(z_hi, in_c.back().z());
  }
  const double z_mid = 0.5 * (z_lo + z_hi);
  for (auto& p : in_c) p.z() -= z_mid;
  MeshBody out;
  out.X_MC.linear() = R;
  out.X_MC.translation() = centroid + R.col(2) * z_mid;

  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(in_c.size()));
  model->addSubModel(in_c, triangles);
  model->endModel();
  model->computeLocalAABB();

  CollisionBody& body = out.body;
  body.link = link;
  body.geometry = model;
  double radius = 0.0, half = 0.0;
  bounding_capsule(in_c, &radius, &half);
  body.outer = fcl::Capsuled(radius, 2.0 * half);
  body.inner = fcl::Capsuled(radius, 0.0);  // unused: has_inner is false
  body.has_inner = false;
  body.fit = CapsuleFit::kNever;
  body.vertices = std::make_shared<const std::vector<Eigen::Vector3d>>(std::move(in_c));
  return out;
}

MeshBody capsule_body(const std::string& link, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      double radius) {
  MeshBody out;
  const Eigen::Vector3d axis = b - a;
  const double length = axis.norm();
  out.X_MC.translation() = 0.5 * (a + b);
  if (length > 1e-12) {
    out.X_MC.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length).toRotationMatrix();
  }
  CollisionBody& body = out.body;
  body.link = link;
  body.geometry = std::make_shared<fcl::Capsuled>(radius, length);
  body.outer = body.inner = fcl::Capsuled(radius, length);
  body.fit = CapsuleFit::kExact;
  return out;
}

}  // namespace dockplan::solver
