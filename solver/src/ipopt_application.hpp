#pragma once
// How every Ipopt solve in the solver starts and what its return status means.

#include <string_view>

#include <IpIpoptApplication.hpp>

namespace dockplan::solver::internal {

/// A new application that reads no options file: Ipopt's default `option_file_name` is
/// ./ipopt.opt, so a stray file in the working directory would change every result. Quiet (no
/// banner, print level 0). Set options on it, then call initialize_ipopt().
Ipopt::SmartPtr<Ipopt::IpoptApplication> new_ipopt_application();

/// IpoptApplication::Initialize(); throws std::runtime_error naming the status when it fails (an
/// option the code sets was refused: a programming error, not bad input).
void initialize_ipopt(Ipopt::IpoptApplication& app);

/// What an OptimizeTNLP / ReOptimizeTNLP return status means for a caller.
enum class IpoptOutcome {
  kSolved,        ///< Solve_Succeeded or Solved_To_Acceptable_Level: the point is a solution
  kNotConverged,  ///< the run ended without a solution (iterations, infeasible, restoration...)
  kError,         ///< the run could not be done (invalid problem/option/number, exception,
                  ///< memory, internal error): its answer says nothing about the problem
};
IpoptOutcome ipopt_outcome(Ipopt::ApplicationReturnStatus status);

/// The status as Ipopt's enum spells it, e.g. "Maximum_Iterations_Exceeded".
std::string_view ipopt_status_name(Ipopt::ApplicationReturnStatus status);

}  // namespace dockplan::solver::internal
