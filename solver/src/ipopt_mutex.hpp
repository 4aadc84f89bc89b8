#pragma once
// One Ipopt solve at a time in this process: Debian's Ipopt 3.11 links MUMPS (sequential), whose
// Fortran state is global, so concurrent solves from several threads corrupt each other.

#include <mutex>

namespace dockplan::solver::internal {

/// Hold this for the whole of IpoptApplication::OptimizeTNLP.
std::mutex& ipopt_mutex();

}  // namespace dockplan::solver::internal
