// ClearanceModel queries. Every query works on per-thread scratch (thread_local, sized once) and
// per-call FCL request/result objects: nothing mutable is shared between threads.
//
// Each pair is first bounded with capsules (FCL's closed-form capsule distance): an outer capsule
// contains the body, an inner one is contained in it. Outer distance >= clearance proves the pair
// clear, inner distance < clearance proves it too close, and when both capsule witness points lie
// on the bodies' own surfaces (a cylinder's curved side, a sphere) the outer distance is the exact
// distance. Only the remaining pairs run FCL's GJK on the real shapes.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>

#include "collision/clearance_body.hpp"

namespace dockplan::solver {
namespace {

// GJK stops when the distance changes by less than this between iterations. FCL's default (1e-6)
// leaves errors of about 1 mm on cylinders; 1e-12 gives about 1e-10 m, which exact gradients need.
constexpr double kGjkTolerance = 1e-12;
// FCL's independent GJK levels off at about 2.5e-8 m below 1e-9; tighter only costs time.
constexpr double kIndepGjkTolerance = 1e-9;
// The independent solver's witness points come from a simplex and may sit up to ~2.5e-8 m inside a
// curved surface; it overrides libccd only when it is closer by more than that noise.
constexpr double kIndepPreferredBelow = 1e-7;
// Penetration depth: neither of FCL's EPAs is usable. libccd's (the GST_LIBCCD signed distance)
// asserts inside its polytope expansion on some contacts (gjk_libccd-inl.h ComputeVisiblePatch, a
// SIGABRT in Debian's assert-enabled FCL 0.7: `dockplan ik --heading 180 --offset 0 0.1 --mode
// axis`); the independent solver's is off by up to 0.19 m on random cylinder contacts (too shallow
// and too deep). The bodies are convex primitives with closed-form support functions, so the depth
// is computed directly: min over unit n of h_A(n) + h_B(-n) (see penetration()).
// Start directions for that minimisation, spread over the sphere (each local minimum's basin is
// a face, an edge or a curved patch of the Minkowski difference: wide at these shapes' sizes).
constexpr int kDepthStarts = 96;
constexpr int kDepthRefined = 3;
constexpr int kDepthIterations = 400;  // per refined start

struct CapsuleBound {
  double distance = 0.0;  // signed distance of the outer capsules, a lower bound for the bodies
  bool exact = false;     // both witness points on the bodies: distance is the bodies' distance
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();
};

struct Scratch {
  std::array<Eigen::Isometry3d, kMaxDof> X_RJ;
  std::vector<Eigen::Isometry3d> X_RC;  // per body: shape frame in the root
  std::vector<Eigen::Isometry3d> X_RK;  // per body: capsule frame in the root
  std::vector<CapsuleBound> bounds;     // per pair
  std::vector<int> pending;             // pairs left for GJK
};

void require_finite(const double* q, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument("clearance: q[" + std::to_string(i) + "] = " +
                                  std::to_string(q[i]) + " is not finite");
    }
  }
}

bool on_body(const CollisionBody& body, const Eigen::Isometry3d& X_RK, const Eigen::Vector3d& p) {
  switch (body.fit) {
    case CapsuleFit::kExact: return true;
    case CapsuleFit::kNever: return false;
    case CapsuleFit::kSide:
      return std::abs(X_RK.linear().col(2).dot(p - X_RK.translation())) <= body.side_half_length;
  }
  return false;
}

CapsuleBound outer_bound(const CollisionBody& a, const Eigen::Isometry3d& X_RKa,
                         const CollisionBody& b, const Eigen::Isometry3d& X_RKb) {
  CapsuleBound bound;
  fcl::detail::capsuleCapsuleDistance(a.outer, X_RKa, b.outer, X_RKb, &bound.distance, &bound.p_a,
                                      &bound.p_b);
  bound.exact = bound.distance > 0.0 && on_body(a, X_RKa, bound.p_a) && on_body(b, X_RKb, bound.p_b);
  return bound;
}

double capsule_distance(const fcl::Capsuled& a, const Eigen::Isometry3d& X_RKa,
                        const fcl::Capsuled& b, const Eigen::Isometry3d& X_RKb) {
  double d = 0.0;
  Eigen::Vector3d p_a, p_b;
  fcl::detail::capsuleCapsuleDistance(a, X_RKa, b, X_RKb, &d, &p_a, &p_b);
  return d;
}

enum class Verdict { kClear, kTooClose, kUnknown };

// The best lower bound of a pair's distance from the capsules that contain the bodies, given the
// outer capsules' distance.
double end_capsule_bound(const CollisionBody& a, const Eigen::Isometry3d& X_RKa,
                         const CollisionBody& b, const Eigen::Isometry3d& X_RKb, double outer) {
  double lower = outer;
  if (a.has_end_capsules) {
    lower = std::max(lower, capsule_distance(a.outer_end, X_RKa, b.outer, X_RKb));
  }
  if (b.has_end_capsules) {
    lower = std::max(lower, capsule_distance(a.outer, X_RKa, b.outer_end, X_RKb));
  }
  if (a.has_end_capsules && b.has_end_capsules) {
    lower = std::max(lower, capsule_distance(a.outer_end, X_RKa, b.outer_end, X_RKb));
  }
  return lower;
}

// Whether a pair whose outer capsules are closer than clearance is clear, from capsules alone:
// any pair of capsules containing the bodies bounds their distance from below, any pair contained
// in them from above.
Verdict capsule_verdict(const CollisionBody& a, const Eigen::Isometry3d& X_RKa,
                        const CollisionBody& b, const Eigen::Isometry3d& X_RKb, double clearance) {
  const bool inner = a.has_inner && b.has_inner;
  if (inner && capsule_distance(a.inner, X_RKa, b.inner, X_RKb) < clearance) return Verdict::kTooClose;
  if (!a.has_end_capsules && !b.has_end_capsules) return Verdict::kUnknown;
  const fcl::Capsuled& a_out = a.has_end_capsules ? a.outer_end : a.outer;
  const fcl::Capsuled& b_out = b.has_end_capsules ? b.outer_end : b.outer;
  if (capsule_distance(a_out, X_RKa, b_out, X_RKb) >= clearance ||
      (a.has_end_capsules && capsule_distance(a.outer_end, X_RKa, b.outer, X_RKb) >= clearance) ||
      (b.has_end_capsules && capsule_distance(a.outer, X_RKa, b.outer_end, X_RKb) >= clearance)) {
    return Verdict::kClear;
  }
  if (!inner) return Verdict::kUnknown;
  const fcl::Capsuled& a_in = a.has_end_capsules ? a.inner_thin : a.inner;
  const fcl::Capsuled& b_in = b.has_end_capsules ? b.inner_thin : b.inner;
  if (capsule_distance(a_in, X_RKa, b_in, X_RKb) < clearance ||
      (a.has_end_capsules && capsule_distance(a.inner_thin, X_RKa, b.inner, X_RKb) < clearance) ||
      (b.has_end_capsules && capsule_distance(a.inner, X_RKa, b.inner_thin, X_RKb) < clearance)) {
    return Verdict::kTooClose;
  }
  return Verdict::kUnknown;
}

void set_points(const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b, double d,
                PairDistance* out) {
  out->bound_only = false;
  out->distance_m = d;
  out->p_a_R = p_a;
  out->p_b_R = p_b;
  const Eigen::Vector3d v = p_a - p_b;
  if (v.norm() > 1e-12 && d != 0.0) out->n_R = v / d;
}

// Support point of a body (the point farthest along the unit vector n, root frame).
Eigen::Vector3d support(const CollisionBody& body, const Eigen::Isometry3d& X_RC, const Eigen::Vector3d& n) {
  const Eigen::Vector3d m = X_RC.linear().transpose() * n;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  if (body.vertices) {  // a mesh: the support point of its convex hull
    double best = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : *body.vertices) {
      if (const double h = v.dot(m); h > best) best = h, p = v;
    }
    return X_RC * p;
  }
  switch (body.geometry->getNodeType()) {
    case fcl::GEOM_SPHERE:
      p = static_cast<const fcl::Sphered&>(*body.geometry).radius * m;
      break;
    case fcl::GEOM_CYLINDER: {
      const auto& c = static_cast<const fcl::Cylinderd&>(*body.geometry);
      const double radial = std::hypot(m.x(), m.y());
      // Along the axis the whole end face supports: its centre is the witness.
      if (radial > 1e-9) p.head<2>() = c.radius / radial * m.head<2>();
      p.z() = std::copysign(0.5 * c.lz, m.z());
      break;
    }
    case fcl::GEOM_BOX: {
      const auto& b = static_cast<const fcl::Boxd&>(*body.geometry);
      for (int i = 0; i < 3; ++i) p[i] = std::abs(m[i]) > 1e-9 ? std::copysign(0.5 * b.side[i], m[i]) : 0.0;
      break;
    }
    case fcl::GEOM_CAPSULE: {
      const auto& c = static_cast<const fcl::Capsuled&>(*body.geometry);
      p = c.radius * m;
      p.z() += std::copysign(0.5 * c.lz, m.z());
      break;
    }
    default:
      throw std::logic_error("clearance: penetration of an unsupported shape");
  }
  return X_RC * p;
}

// Width of the overlap along n: h_A(n) + h_B(-n), the support function of A - B. Its minimum over
// unit n is the penetration depth and the minimiser the direction B pushes A.
double overlap(const CollisionBody& a, const Eigen::Isometry3d& X_RCa, const CollisionBody& b,
               const Eigen::Isometry3d& X_RCb, const Eigen::Vector3d& n) {
  return n.dot(support(a, X_RCa, n)) - n.dot(support(b, X_RCb, -n));
}

const std::array<Eigen::Vector3d, kDepthStarts>& depth_starts() {
  static const std::array<Eigen::Vector3d, kDepthStarts> starts = [] {
    std::array<Eigen::Vector3d, kDepthStarts> out;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < kDepthStarts; ++k) {  // Fibonacci sphere
      const double z = 1.0 - (2.0 * k + 1.0) / kDepthStarts;
      const double r = std::sqrt(1.0 - z * z);
      out[static_cast<std::size_t>(k)] = Eigen::Vector3d(r * std::cos(golden * k), r * std::sin(golden * k), z);
    }
    return out;
  }();
  return starts;
}

// Pattern search on the sphere from n: steps along eight tangent directions, halving the angle
// when none lowers the overlap. The overlap is convex and 1-homogeneous but not smooth (edges,
// rims), which a gradient would stall on.
double refine_depth(const CollisionBody& a, const Eigen::Isometry3d& X_RCa, const CollisionBody& b,
                    const Eigen::Isometry3d& X_RCb, Eigen::Vector3d* n) {
  double best = overlap(a, X_RCa, b, X_RCb, *n);
  // The step grows after a move (a long valley is crossed in few steps) and the search is capped:
  // a fixed step crept along valleys for up to 0.3 s on one pair.
  int iterations = 0;
  for (double step = 0.1; step > 1e-9 && iterations < kDepthIterations; ++iterations) {
    const Eigen::Vector3d t1 = n->unitOrthogonal();
    const Eigen::Vector3d t2 = n->cross(t1);
    bool moved = false;
    for (int k = 0; k < 8; ++k) {
      const double phi = k * std::numbers::pi / 4.0;
      const Eigen::Vector3d trial =
          (*n * std::cos(step) + (std::cos(phi) * t1 + std::sin(phi) * t2) * std::sin(step)).normalized();
      const double h = overlap(a, X_RCa, b, X_RCb, trial);
      if (h < best) {
        best = h;
        *n = trial;
        moved = true;
        break;
      }
    }
    step = moved ? std::min(2.0 * step, 0.2) : 0.5 * step;
  }
  return best;
}

// Penetrating or touching pair (GJK found the shapes intersecting): the minimum translation that
// separates them, from the support functions (see kDepthStarts).
void penetration(const CollisionBody& a, const Eigen::Isometry3d& X_RCa, const CollisionBody& b,
                 const Eigen::Isometry3d& X_RCb, PairDistance* out) {
  out->depth_estimated = false;
  out->bound_only = false;
  std::array<std::pair<double, int>, kDepthStarts> start;
  const auto& starts = depth_starts();
  for (int k = 0; k < kDepthStarts; ++k) {
    start[static_cast<std::size_t>(k)] = {overlap(a, X_RCa, b, X_RCb, starts[static_cast<std::size_t>(k)]), k};
  }
  std::partial_sort(start.begin(), start.begin() + kDepthRefined, start.end());
  double depth = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  for (int r = 0; r < kDepthRefined; ++r) {
    Eigen::Vector3d n = starts[static_cast<std::size_t>(start[static_cast<std::size_t>(r)].second)];
    const double h = refine_depth(a, X_RCa, b, X_RCb, &n);
    if (h < depth) depth = h, normal = n;
  }
  depth = std::max(depth, 0.0);  // touching, within GJK's tolerance
  // B pushes A along -normal: moving A that way increases the distance. The witness on A is its
  // support point (whose velocity gives the depth's derivative); the one on B is depth behind it
  // on B's supporting plane (B's own support point can sit elsewhere on a flat face).
  out->n_R = -normal;
  out->distance_m = -depth;
  out->depth_estimated = a.vertices != nullptr || b.vertices != nullptr;  // a mesh's convex hull
  out->p_a_R = support(a, X_RCa, normal);
  out->p_b_R = out->p_a_R - depth * normal;
}

// GJK distance of separated shapes with one of FCL's two solvers; false when they intersect.
bool gjk_distance(fcl::GJKSolverType solver, const CollisionBody& a, const Eigen::Isometry3d& X_RCa,
                  const CollisionBody& b, const Eigen::Isometry3d& X_RCb, fcl::DistanceResultd* result) {
  const double tolerance = solver == fcl::GST_LIBCCD ? kGjkTolerance : kIndepGjkTolerance;
  const fcl::DistanceRequestd request(true, false, 0.0, 0.0, tolerance, solver);
  fcl::distance(a.geometry.get(), X_RCa, b.geometry.get(), X_RCb, request, *result);
  return result->min_distance > 0.0;
}

// Both GJK solvers, keeping the closer witness pair: each returns two points on (within noise) the
// shapes, so either distance bounds the true one from above. libccd is the more accurate (~1e-10 m)
// but stalls on exactly parallel flat faces (coaxial cylinders face to face: 0.412 m for 0.4 m; for
// boxes see github.com/flexible-collision-library/fcl/issues/508), where the independent solver is right. A solver that finds the shapes intersecting proves it. When libccd
// is already below enough_below (an upper bound below it answers the caller), it alone reports.
void exact_distance(const CollisionBody& a, const Eigen::Isometry3d& X_RCa, const CollisionBody& b,
                    const Eigen::Isometry3d& X_RCb, PairDistance* out,
                    double enough_below = -std::numeric_limits<double>::infinity()) {
  fcl::DistanceResultd ccd;
  fcl::DistanceResultd indep;
  if (!gjk_distance(fcl::GST_LIBCCD, a, X_RCa, b, X_RCb, &ccd)) {
    return penetration(a, X_RCa, b, X_RCb, out);
  }
  if (ccd.min_distance >= enough_below && !gjk_distance(fcl::GST_INDEP, a, X_RCa, b, X_RCb, &indep)) {
    return penetration(a, X_RCa, b, X_RCb, out);
  }
  const bool use_indep = ccd.min_distance >= enough_below &&
                         indep.min_distance < ccd.min_distance - kIndepPreferredBelow;
  const fcl::DistanceResultd& best = use_indep ? indep : ccd;
  out->depth_estimated = false;
  set_points(best.nearest_points[0], best.nearest_points[1], best.min_distance, out);
}

class Query {
 public:
  Query(const internal::ClearanceData& data, const double* q) : data_(data), s_(scratch()) {
    const KinematicChain& chain = data.chain;
    require_finite(q, chain.dof());
    chain.joint_frames(q, s_.X_RJ.data());
    const std::size_t n = data.bodies.size();
    s_.X_RC.resize(n);
    s_.X_RK.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const CollisionBody& body = data.bodies[i];
      s_.X_RC[i] = body.joint < 0 ? body.X_JC : s_.X_RJ[static_cast<std::size_t>(body.joint)] * body.X_JC;
      s_.X_RK[i] = s_.X_RC[i];
      s_.X_RK[i].linear() = s_.X_RC[i].linear() * body.R_CK;
    }
    s_.bounds.resize(data.pairs.size());
    s_.pending.clear();
  }

  std::size_t pair_count() const { return data_.pairs.size(); }

  CapsuleBound bound(std::size_t pair) const {
    const PairBodies& p = data_.pair_bodies[pair];
    return outer_bound(body(p.a), s_.X_RK[idx(p.a)], body(p.b), s_.X_RK[idx(p.b)]);
  }

  double lower_bound(std::size_t pair, double outer) const {
    const PairBodies& p = data_.pair_bodies[pair];
    return end_capsule_bound(body(p.a), s_.X_RK[idx(p.a)], body(p.b), s_.X_RK[idx(p.b)], outer);
  }

  Verdict verdict(std::size_t pair, double clearance) const {
    const PairBodies& p = data_.pair_bodies[pair];
    return capsule_verdict(body(p.a), s_.X_RK[idx(p.a)], body(p.b), s_.X_RK[idx(p.b)], clearance);
  }

  void exact(std::size_t pair, PairDistance* out,
             double enough_below = -std::numeric_limits<double>::infinity()) const {
    const PairBodies& p = data_.pair_bodies[pair];
    out->pair = static_cast<int>(pair);
    exact_distance(body(p.a), s_.X_RC[idx(p.a)], body(p.b), s_.X_RC[idx(p.b)], out, enough_below);
  }

  // The pair's distance: from its capsule bound when that is exact, else from GJK.
  void distance(std::size_t pair, const CapsuleBound& bound, PairDistance* out) const {
    if (!bound.exact) return exact(pair, out);
    out->pair = static_cast<int>(pair);
    out->depth_estimated = false;
    set_points(bound.p_a, bound.p_b, bound.distance, out);
  }

  Scratch& scratch_space() const { return s_; }

 private:
  static Scratch& scratch() {
    thread_local Scratch s;
    return s;
  }
  static std::size_t idx(int i) { return static_cast<std::size_t>(i); }
  const CollisionBody& body(int i) const { return data_.bodies[idx(i)]; }

  const internal::ClearanceData& data_;
  Scratch& s_;
};

}  // namespace

double ClearanceModel::min_clearance(const double* q, ClearancePair* which) const {
  const Query query(*data_, q);
  Scratch& s = query.scratch_space();
  PairDistance best;
  for (std::size_t i = 0; i < query.pair_count(); ++i) {
    s.bounds[i] = query.bound(i);
    if (s.bounds[i].exact) {
      if (s.bounds[i].distance < best.distance_m) query.distance(i, s.bounds[i], &best);
    } else {
      s.bounds[i].distance = query.lower_bound(i, s.bounds[i].distance);
      s.pending.push_back(static_cast<int>(i));
    }
  }
  // Refine the closest-bounded pairs first; stop when no bound can beat the best distance.
  std::sort(s.pending.begin(), s.pending.end(), [&s](int x, int y) {
    return s.bounds[static_cast<std::size_t>(x)].distance < s.bounds[static_cast<std::size_t>(y)].distance;
  });
  PairDistance candidate;
  for (const int i : s.pending) {
    if (s.bounds[static_cast<std::size_t>(i)].distance >= best.distance_m) break;
    query.exact(static_cast<std::size_t>(i), &candidate);
    if (candidate.distance_m < best.distance_m) best = candidate;
  }
  if (which != nullptr) {
    which->distance = best;
    which->link_a = which->link_b = {};
    if (best.pair >= 0) {
      which->link_a = data_->pairs[static_cast<std::size_t>(best.pair)].link_a;
      which->link_b = data_->pairs[static_cast<std::size_t>(best.pair)].link_b;
    }
  }
  return best.distance_m;
}

void ClearanceModel::pair_distances(const double* q, std::vector<PairDistance>* out,
                                    double exact_below_m) const {
  if (std::isnan(exact_below_m)) throw std::invalid_argument("clearance: exact_below_m is NaN");
  const Query query(*data_, q);
  out->resize(query.pair_count());
  for (std::size_t i = 0; i < query.pair_count(); ++i) {
    const CapsuleBound bound = query.bound(i);
    PairDistance& d = (*out)[i];
    if (!bound.exact && bound.distance >= exact_below_m) {
      d.pair = static_cast<int>(i);
      d.depth_estimated = false;
      set_points(bound.p_a, bound.p_b, bound.distance, &d);
      d.bound_only = true;
      continue;
    }
    query.distance(i, bound, &d);
  }
}

bool ClearanceModel::is_clear(const double* q, double clearance_m) const {
  if (!std::isfinite(clearance_m)) {
    throw std::invalid_argument("clearance: clearance_m = " + std::to_string(clearance_m) +
                                " is not finite");
  }
  const Query query(*data_, q);
  Scratch& s = query.scratch_space();
  // Capsule bounds first: they settle most pairs, and any pair proven too close ends the query.
  for (std::size_t i = 0; i < query.pair_count(); ++i) {
    const CapsuleBound bound = query.bound(i);
    if (bound.distance >= clearance_m) continue;
    if (bound.exact) return false;
    const Verdict verdict = query.verdict(i, clearance_m);
    if (verdict == Verdict::kTooClose) return false;
    if (verdict == Verdict::kUnknown) s.pending.push_back(static_cast<int>(i));
  }
  PairDistance d;
  for (const int i : s.pending) {
    query.exact(static_cast<std::size_t>(i), &d, clearance_m);
    if (!(d.distance_m >= clearance_m)) return false;
  }
  return true;
}

void ClearanceModel::distance_gradient(const double* q, const PairDistance& d, double* grad) const {
  if (d.pair < 0 || d.pair >= static_cast<int>(data_->pairs.size())) {
    throw std::invalid_argument("clearance: pair index " + std::to_string(d.pair) +
                                " is not one of the model's " +
                                std::to_string(data_->pairs.size()) + " pairs");
  }
  const KinematicChain& chain = data_->chain;
  require_finite(q, chain.dof());
  std::array<Eigen::Isometry3d, kMaxDof> X_RJ;
  chain.joint_frames(q, X_RJ.data());
  const PairBodies& p = data_->pair_bodies[static_cast<std::size_t>(d.pair)];
  const int joint_a = data_->bodies[static_cast<std::size_t>(p.a)].joint;
  const int joint_b = data_->bodies[static_cast<std::size_t>(p.b)].joint;
  // d(distance)/dq_i = n̂ · (v_a − v_b), v the velocity of each witness point for unit q̇_i.
  for (int i = 0; i < chain.dof(); ++i) {
    const Eigen::Isometry3d& X = X_RJ[static_cast<std::size_t>(i)];
    const Eigen::Vector3d axis = X.linear() * chain.joint(i).axis;
    const auto point_velocity = [&](const Eigen::Vector3d& p_R) -> Eigen::Vector3d {
      if (chain.joint(i).is_prismatic()) return axis;
      return axis.cross(p_R - X.translation());
    };
    double g = 0.0;
    if (i <= joint_a) g += d.n_R.dot(point_velocity(d.p_a_R));
    if (i <= joint_b) g -= d.n_R.dot(point_velocity(d.p_b_R));
    grad[i] = g;
  }
}

}  // namespace dockplan::solver
