#include "dockplan/solver/kinematics/reach.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace dockplan::solver {
namespace {

// The set the distance is measured from: the line through point along direction (a joint axis),
// or the point alone when direction is zero.
struct Anchor {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;  // unit, or zero
};

Anchor first_axis(const KinematicChain& chain) {
  const Joint& j = chain.joint(0);
  return {j.X_PJ.translation(), j.X_PJ.linear() * j.axis};
}

// Distance from the anchor to the tip, and the unit direction it grows along.
double anchor_distance(const Anchor& anchor, const Eigen::Vector3d& p, Eigen::Vector3d* radial) {
  Eigen::Vector3d r = p - anchor.point;
  r -= anchor.direction * anchor.direction.dot(r);
  const double d = r.norm();
  *radial = d > 0.0 ? Eigen::Vector3d(r / d) : Eigen::Vector3d::Zero();
  return d;
}

// Position range a search may use: the limits, or one turn for a continuous joint.
std::pair<double, double> search_range(const Joint& j) {
  if (j.type == JointType::kContinuous) return {-std::numbers::pi, std::numbers::pi};
  return {j.limits.lower, j.limits.upper};
}

double distance_at(const KinematicChain& chain, const Anchor& anchor, const JointVector& q,
                   Eigen::Vector3d* radial) {
  return anchor_distance(anchor, chain.tip_pose(q.data()).p_RT, radial);
}

// Projected gradient ascent on the distance, with a growing / halving step.
double refine(const KinematicChain& chain, const Anchor& anchor, JointVector q) {
  Eigen::Vector3d radial;
  double best = distance_at(chain, anchor, q, &radial);
  double step = 0.1;
  Jacobian J;
  for (int iteration = 0; iteration < 400 && step > 1e-10; ++iteration) {
    chain.jacobian(q.data(), &J);
    JointVector gradient = (radial.transpose() * J.topRows<3>()).transpose();
    if (gradient.norm() < 1e-12) break;
    gradient.normalize();
    JointVector trial = q + step * gradient;
    for (int i = 0; i < chain.dof(); ++i) {
      const auto [lo, hi] = search_range(chain.joint(i));
      trial[i] = std::clamp(trial[i], lo, hi);
    }
    Eigen::Vector3d trial_radial;
    const double d = distance_at(chain, anchor, trial, &trial_radial);
    if (d > best) {
      best = d;
      q = trial;
      radial = trial_radial;
      step *= 1.5;
    } else {
      step *= 0.5;
    }
  }
  return best;
}

double farthest(const KinematicChain& chain, const Anchor& anchor) {
  std::mt19937_64 rng(20261213);
  constexpr int kSamples = 2000;
  constexpr int kRefined = 8;
  std::vector<std::pair<double, JointVector>> samples;
  samples.reserve(kSamples);
  for (int s = 0; s < kSamples; ++s) {
    JointVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      const auto [lo, hi] = search_range(chain.joint(i));
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    Eigen::Vector3d radial;
    samples.emplace_back(distance_at(chain, anchor, q, &radial), q);
  }
  std::partial_sort(samples.begin(), samples.begin() + kRefined, samples.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  double best = 0.0;
  for (int k = 0; k < kRefined; ++k) best = std::max(best, refine(chain, anchor, samples[k].second));
  return best;
}

}  // namespace

double reach(const KinematicChain& chain) { return farthest(chain, first_axis(chain)); }

double reach_from_point(const KinematicChain& chain, const Eigen::Vector3d& p_R) {
  return farthest(chain, {p_R, Eigen::Vector3d::Zero()});
}

double reach_upper_bound(const KinematicChain& chain) {
  double bound = chain.X_LT().translation().norm();
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& joint = chain.joint(i);
    if (i > 0) bound += joint.X_PJ.translation().norm();
    if (joint.is_prismatic()) bound += std::max(std::abs(joint.limits.lower), std::abs(joint.limits.upper));
  }
  return bound;
}

}  // namespace dockplan::solver
