// ClearanceModel::Load: link collision geometry from the URDF (urdfdom), bounding capsules, the
// allowed-collision list (SRDF) and the pairs to check.

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <urdf_parser/urdf_parser.h>

#include "collision/clearance_body.hpp"
#include "collision/clearance_mesh.hpp"
#include "dockplan/solver/kinematics/model_error.hpp"
#include "kinematics/urdf_pose.hpp"

namespace dockplan::solver {
namespace {

using internal::to_isometry;

using LinkPair = std::pair<std::string, std::string>;
LinkPair ordered(const std::string& a, const std::string& b) {
  return a < b ? LinkPair{a, b} : LinkPair{b, a};
}

class ClearanceBuilder {
 public:
  ClearanceBuilder(const KinematicChain& chain, std::filesystem::path urdf, ClearanceOptions options)
      : chain_(chain), urdf_(std::move(urdf)), srdf_(options.srdf), options_(std::move(options)) {}

  internal::ClearanceData build() {
    parse();
    internal::ClearanceData data{chain_, {}, {}, {}, {}, {}, {}};
    add_bodies(&data.bodies, &data.warnings);
    read_srdf(&data);
    add_pairs(&data);
    return data;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError(urdf_.string() + ": " + what);
  }

  void parse() {
    if (!std::filesystem::is_regular_file(urdf_)) fail("no such file");
    model_ = urdf::parseURDFFile(urdf_.string());
    if (!model_) fail("malformed URDF");
    if (model_->getName() != chain_.model_name()) {
      fail("robot '" + model_->getName() + "' is not the chain's model '" + chain_.model_name() + "'");
    }
  }

  // Static links (joint -1) come first in chain.links(), so bodies keep that order.
  void add_bodies(std::vector<CollisionBody>* bodies, std::vector<std::string>* warnings) const {
    for (const ChainLink& link : chain_.links()) {
      const urdf::LinkConstSharedPtr ulink = model_->getLink(link.name);
      if (!ulink) fail("the chain's link '" + link.name + "' is not in this URDF");
      for (const urdf::CollisionSharedPtr& c : ulink->collision_array) {
        if (!c || !c->geometry) continue;
        CollisionBody body;
        if (c->geometry->type == urdf::Geometry::MESH) {
          const FoundMesh mesh = make_mesh_body(*ulink, static_cast<const urdf::Mesh&>(*c->geometry), warnings);
          body = mesh.body;
          body.X_JC = link.X_JL * (mesh.found ? to_isometry(c->origin) * mesh.X_MC : mesh.X_MC);
        } else {
          body = make_body(link.name, *c->geometry);
          body.X_JC = link.X_JL * to_isometry(c->origin);
        }
        body.joint = link.joint;
        bodies->push_back(std::move(body));
      }
    }
    std::stable_sort(bodies->begin(), bodies->end(), [](const auto& x, const auto& y) {
      return (x.joint < 0) > (y.joint < 0);
    });
  }

  struct FoundMesh : MeshBody {
    bool found = false;
  };

  // A mesh from its file, or, when no file is found, the link's bounding capsule (placed in the
  // link frame, not the collision origin) with a warning.
  FoundMesh make_mesh_body(const urdf::Link& link, const urdf::Mesh& mesh,
                           std::vector<std::string>* warnings) const {
    std::vector<std::filesystem::path> tried;
    FoundMesh out;
    if (const auto file = resolve_mesh(mesh.filename, urdf_, options_.package_paths, &tried)) {
      const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      if (!scale.allFinite() || scale.minCoeff() <= 0.0) {
        std::ostringstream v;
        v << scale.transpose();
        fail("link '" + link.name + "': <mesh scale=\"" + v.str() + "\"> must be finite and > 0");
      }
      static_cast<MeshBody&>(out) = load_mesh_body(link.name, *file, scale);
      out.found = true;
      return out;
    }
    // The link's extent as its joints see it: from its origin to the farthest child joint.
    Eigen::Vector3d far = Eigen::Vector3d::Zero();
    for (const auto& child : link.child_joints) {
      const urdf::Vector3& p = child->parent_to_joint_origin_transform.position;
      const Eigen::Vector3d c(p.x, p.y, p.z);
      if (c.norm() > far.norm()) far = c;
    }
    const double radius = std::max(0.25 * far.norm(), 0.03);
    static_cast<MeshBody&>(out) = capsule_body(link.name, Eigen::Vector3d::Zero(), far, radius);
    std::ostringstream line;
    line << "link '" << link.name << "': mesh '" << mesh.filename << "' not found";
    if (mesh.filename.rfind("package://", 0) == 0 && options_.package_paths.empty()) {
      line << " (no --package-path given)";
    } else if (!tried.empty()) {
      line << " (looked at " << tried.front().string() << (tried.size() > 1 ? ", ..." : "") << ")";
    }
    line << ": approximated by a capsule of radius " << radius << " m and length " << far.norm()
         << " m from the link origin to its farthest child joint";
    warnings->push_back(line.str());
    return out;
  }

  void check_size(const std::string& link, const std::string& element, double value) const {
    if (!std::isfinite(value) || value <= 0.0) {
      std::ostringstream v;
      v << value;
      fail("link '" + link + "': <collision><geometry><" + element + "=\"" + v.str() +
           "\"> must be finite and > 0");
    }
  }

  CollisionBody make_body(const std::string& link, const urdf::Geometry& g) const {
    CollisionBody body;
    body.link = link;
    switch (g.type) {
      case urdf::Geometry::SPHERE: {
        const double r = static_cast<const urdf::Sphere&>(g).radius;
        check_size(link, "sphere radius", r);
        body.geometry = std::make_shared<fcl::Sphered>(r);
        body.outer = body.inner = fcl::Capsuled(r, 0.0);
        body.fit = CapsuleFit::kExact;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(g);
        check_size(link, "cylinder radius", cyl.radius);
        check_size(link, "cylinder length", cyl.length);
        body.geometry = std::make_shared<fcl::Cylinderd>(cyl.radius, cyl.length);
        body.outer = fcl::Capsuled(cyl.radius, cyl.length);
        const double r_in = std::min(cyl.radius, 0.5 * cyl.length);
        body.inner = fcl::Capsuled(r_in, cyl.length - 2.0 * r_in);
        body.has_end_capsules = true;
        body.outer_end = fcl::Capsuled(std::hypot(cyl.radius, r_in), cyl.length - 2.0 * r_in);
        body.inner_thin = fcl::Capsuled(0.25 * r_in, cyl.length - 0.5 * r_in);
        body.fit = CapsuleFit::kSide;
        body.side_half_length = 0.5 * cyl.length;
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& dim = static_cast<const urdf::Box&>(g).dim;
        check_size(link, "box size x", dim.x);
        check_size(link, "box size y", dim.y);
        check_size(link, "box size z", dim.z);
        body.geometry = std::make_shared<fcl::Boxd>(dim.x, dim.y, dim.z);
        box_capsules(Eigen::Vector3d(dim.x, dim.y, dim.z), &body);
        break;
      }
      default:
        fail("link '" + link + "': unsupported <collision> geometry");
    }
    return body;
  }

  // Capsules along the box's longest axis: the outer one reaches the corners, the inner one fits
  // between the two nearest faces.
  static void box_capsules(const Eigen::Vector3d& size, CollisionBody* body) {
    const Eigen::Vector3d half = 0.5 * size;
    Eigen::Index k = 0;
    half.maxCoeff(&k);
    const Eigen::Index i = (k + 1) % 3;
    const Eigen::Index j = (k + 2) % 3;
    body->R_CK.col(0) = Eigen::Vector3d::Unit(i);
    body->R_CK.col(1) = Eigen::Vector3d::Unit(j);
    body->R_CK.col(2) = Eigen::Vector3d::Unit(k);
    body->outer = fcl::Capsuled(std::hypot(half[i], half[j]), size[k]);
    const double r_in = std::min(half[i], half[j]);
    body->inner = fcl::Capsuled(r_in, size[k] - 2.0 * r_in);
    body->fit = CapsuleFit::kNever;
  }

  void read_srdf(internal::ClearanceData* data) const {
    std::filesystem::path file = srdf_;
    if (file.empty()) {
      file = ClearanceModel::default_srdf(urdf_);
      if (!std::filesystem::exists(file)) return;  // no allowed-collision list: check every pair
    } else if (!std::filesystem::is_regular_file(file)) {
      throw ModelError(file.string() + ": no such file");
    }
    std::vector<urdf::LinkSharedPtr> links;
    model_->getLinks(links);
    std::vector<std::string> names;
    for (const auto& l : links) names.push_back(l->name);
    data->allowed = read_allowed_collisions(file, model_->getName(), names);
    data->srdf = file;
  }

  // Parent/child links, and links joined through zero-length links (a link whose child joint on
  // the way sits at its own origin, e.g. a wrist between intersecting axes): they touch by design.
  std::set<LinkPair> adjacent_pairs() const {
    std::set<LinkPair> adjacent;
    std::vector<urdf::LinkSharedPtr> links;
    model_->getLinks(links);
    for (const auto& link : links) {
      urdf::LinkConstSharedPtr child = link;
      while (child->parent_joint) {
        const urdf::LinkConstSharedPtr parent = model_->getLink(child->parent_joint->parent_link_name);
        adjacent.insert(ordered(link->name, parent->name));
        const urdf::Vector3& offset = child->parent_joint->parent_to_joint_origin_transform.position;
        const bool zero_length = std::abs(offset.x) < 1e-12 && std::abs(offset.y) < 1e-12 &&
                                 std::abs(offset.z) < 1e-12;
        if (!zero_length) break;
        child = parent;
      }
    }
    // Through links without collision geometry (offset frames, flanges): their neighbours meet
    // at them, so every two links joined by a path of such links are adjacent.
    const auto bare = [](const urdf::LinkConstSharedPtr& l) { return l->collision_array.empty() && !l->collision; };
    const auto neighbours = [this](const urdf::LinkConstSharedPtr& l) {
      std::vector<urdf::LinkConstSharedPtr> out;
      if (l->parent_joint) out.push_back(model_->getLink(l->parent_joint->parent_link_name));
      for (const auto& c : l->child_links) out.push_back(c);
      return out;
    };
    for (const auto& link : links) {
      std::set<std::string> seen{link->name};
      std::vector<urdf::LinkConstSharedPtr> stack{link};
      while (!stack.empty()) {
        const urdf::LinkConstSharedPtr at = stack.back();
        stack.pop_back();
        for (const auto& next : neighbours(at)) {
          if (!seen.insert(next->name).second) continue;
          adjacent.insert(ordered(link->name, next->name));
          if (bare(next)) stack.push_back(next);
        }
      }
    }
    return adjacent;
  }

  void add_pairs(internal::ClearanceData* data) const {
    std::set<LinkPair> skip = adjacent_pairs();
    std::set<LinkPair> exempt;
    for (const AllowedCollision& a : data->allowed) exempt.insert(ordered(a.link1, a.link2));
    const std::vector<CollisionBody>& bodies = data->bodies;
    for (std::size_t a = 0; a < bodies.size(); ++a) {
      if (bodies[a].joint < 0) continue;
      for (std::size_t b = 0; b < bodies.size(); ++b) {
        // Arm bodies pair with the arm bodies before them only; same-joint bodies never move apart.
        const bool self = bodies[b].joint >= 0;
        if (self && (b >= a || bodies[b].joint == bodies[a].joint)) continue;
        const LinkPair names = ordered(bodies[a].link, bodies[b].link);
        if (bodies[a].link == bodies[b].link || skip.count(names) || exempt.count(names)) continue;
        data->pairs.push_back({bodies[a].link, bodies[b].link, self});
        data->pair_bodies.push_back({static_cast<int>(a), static_cast<int>(b)});
      }
    }
  }

  const KinematicChain& chain_;
  std::filesystem::path urdf_;
  std::filesystem::path srdf_;
  ClearanceOptions options_;
  urdf::ModelInterfaceSharedPtr model_;
};

}  // namespace

ClearanceModel::ClearanceModel(std::shared_ptr<const internal::ClearanceData> data) : data_(std::move(data)) {}

ClearanceModel ClearanceModel::Load(const KinematicChain& chain, const std::filesystem::path& urdf,
                                    const std::filesystem::path& srdf) {
  ClearanceOptions options;
  options.srdf = srdf;
  return Load(chain, urdf, options);
}

ClearanceModel ClearanceModel::Load(const KinematicChain& chain, const std::filesystem::path& urdf,
                                    const ClearanceOptions& options) {
  return ClearanceModel(std::make_shared<const internal::ClearanceData>(ClearanceBuilder(chain, urdf, options).build()));
}

std::filesystem::path ClearanceModel::default_srdf(const std::filesystem::path& urdf) {
  return urdf.parent_path() / (urdf.stem().string() + ".srdf");
}

int ClearanceModel::dof() const { return data_->chain.dof(); }
const std::vector<CheckedPair>& ClearanceModel::pairs() const { return data_->pairs; }
const std::vector<AllowedCollision>& ClearanceModel::allowed_collisions() const {
  return data_->allowed;
}
const std::filesystem::path& ClearanceModel::srdf_path() const { return data_->srdf; }
const std::vector<std::string>& ClearanceModel::warnings() const { return data_->warnings; }

}  // namespace dockplan::solver
