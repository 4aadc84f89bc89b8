#pragma once
// Private to solver/: what the transcription NLPs share about Ipopt's conventions.

#include <cmath>

#include <IpTNLP.hpp>

namespace dockplan::solver::internal {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's "no bound" (nlp_lower_bound_inf / nlp_upper_bound_inf default to ∓1e19).
inline constexpr double kInfinity = 2e19;

inline double finite_or_inf(double x) { return std::isfinite(x) ? x : std::copysign(kInfinity, x); }

}  // namespace dockplan::solver::internal
