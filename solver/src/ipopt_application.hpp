#pragma once
// How the solver uses Ipopt: every application lives in an IpoptSession, and what an Ipopt return
// status means for a caller.
//
// Why one lock around everything. Debian's Ipopt 3.11 has one linear solver, MUMPS (sequential),
// whose Fortran state is process-global: two MUMPS calls from two threads at once corrupt each
// other. MUMPS is called not only while optimising: its instance is created (job -1) when an
// optimisation builds its algorithm and torn down (job -2) when that algorithm is destroyed, by
// the next OptimizeTNLP or by the application's destructor. So a lock held around OptimizeTNLP
// only is not enough: an application destroyed elsewhere (a thread_local one at thread exit, say)
// tears MUMPS down while another thread solves. An IpoptSession therefore takes the one lock for
// each thing it does with its application: creating and initialising it (constructor),
// optimising (optimize, reoptimize, which also read the statistics), and destroying it
// (destructor). Only ipopt_application.cpp includes IpIpoptApplication.hpp (this header declares
// the class only), so no other code can create, run or destroy an application, and no Ipopt or
// MUMPS call runs outside the lock, whichever thread or destructor (a thread_local one at thread
// exit included) makes it.
//
// Ownership. A session is used by one thread at a time: Ipopt's SmartPtr reference counts are
// plain integers, so the TNLPs a session retains (the application keeps the last one until the
// next optimisation or its destruction) must not be shared between threads either. Holders: one
// thread_local session per thread for the constrained IK (DockingPoseSolver is shared between
// threads; its solves are serialised by the lock anyway), and one session per formulation inside
// each TranscriptionSolver (owned by one planner object, used by one thread at a time).

#include <functional>
#include <string_view>

#include <IpOptionsList.hpp>
#include <IpReturnCodes.hpp>
#include <IpSmartPtr.hpp>
#include <IpTNLP.hpp>

namespace Ipopt {
class IpoptApplication;
}

namespace dockplan::solver::internal {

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

/// One run of a session: Ipopt's status, what it means, and the iterations it took.
struct IpoptRun {
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  IpoptOutcome outcome = IpoptOutcome::kError;
  int iterations = 0;
};

/// An owned, initialised IpoptApplication whose every use holds the process's one Ipopt lock
/// (see the top of this file). Not copyable or movable; not for concurrent use.
class IpoptSession {
 public:
  /// Creates the application, applies the options every solve shares (no options file: Ipopt's
  /// default `option_file_name` is ./ipopt.opt, so a stray file in the working directory would
  /// change every result; no banner; print level 0), then `options`, then initialises it. Throws
  /// std::runtime_error naming the status when Initialize() fails (an option the code sets was
  /// refused: a programming error, not bad input).
  explicit IpoptSession(const std::function<void(Ipopt::OptionsList&)>& options);
  /// Destroys the application, and with it MUMPS' instance, under the lock.
  ~IpoptSession();
  IpoptSession(const IpoptSession&) = delete;
  IpoptSession& operator=(const IpoptSession&) = delete;

  /// OptimizeTNLP. The application keeps `tnlp` until the next run or its destruction.
  IpoptRun optimize(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp);
  /// ReOptimizeTNLP: `tnlp` must be the one this session optimised last (same structure).
  IpoptRun reoptimize(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp);

 private:
  IpoptRun run(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, bool reuse);

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
};

}  // namespace dockplan::solver::internal
