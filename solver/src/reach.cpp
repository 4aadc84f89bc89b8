#include "dockplan/solver/reach.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace dockplan::solver {
namespace {

struct AxisLine {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;  // unit
};

AxisLine first_axis(const KinematicChain& chain) {
  const Joint& j = chain.joint(0);
  return {j.X_PJ.translation(), j.X_PJ.linear() * j.axis};
}

// Distance from the axis to the tip, and the unit radial direction it grows along.
double radial_distance(const AxisLine& axis, const Eigen::Vector3d& p, Eigen::Vector3d* radial) {
  Eigen::Vector3d r = p - axis.point;
  r -= axis.direction * axis.direction.dot(r);
  const double d = r.norm();
  *radial = d > 0.0 ? Eigen::Vector3d(r / d) : Eigen::Vector3d::Zero();
  return d;
}

// Position range a search may use: the limits, or one turn for a continuous joint.
std::pair<double, double> search_range(const Joint& j) {
  if (j.type == JointType::kContinuous) return {-std::numbers::pi, std::numbers::pi};
  return {j.limits.lower, j.limits.upper};
}

double distance_at(const KinematicChain& chain, const AxisLine& axis, const JointVector& q,
                   Eigen::Vector3d* radial) {
  return radial_distance(axis, chain.tip_pose(q.data()).p_RT, radial);
}

// Projected gradient ascent on the radial distance, with a halving step.
double refine(const KinematicChain& chain, const AxisLine& axis, JointVector q) {
  Eigen::Vector3d radial;
  double best = distance_at(chain, axis, q, &radial);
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
    const double d = distance_at(chain, axis, trial, &trial_radial);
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

}  // namespace

double reach(const KinematicChain& chain) {
  const AxisLine axis = first_axis(chain);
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
    samples.emplace_back(distance_at(chain, axis, q, &radial), q);
  }
  std::partial_sort(samples.begin(), samples.begin() + kRefined, samples.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  double best = 0.0;
  for (int k = 0; k < kRefined; ++k) best = std::max(best, refine(chain, axis, samples[k].second));
  return best;
}

}  // namespace dockplan::solver
