#include "ipopt_application.hpp"

#include <mutex>
#include <stdexcept>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

namespace dockplan::solver::internal {

namespace {

// The one lock: see ipopt_application.hpp. Never destroyed, so a session destroyed during static
// or thread-local destruction at exit still finds it.
std::mutex& ipopt_mutex() {
  static std::mutex* const m = new std::mutex;
  return *m;
}

}  // namespace

IpoptSession::IpoptSession(const std::function<void(Ipopt::OptionsList&)>& options) {
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("option_file_name", "");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  options(*app->Options());
  const Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status != Ipopt::Solve_Succeeded) {
    // `app` is released here, still under the lock.
    throw std::runtime_error("Ipopt initialisation failed: " + std::string(ipopt_status_name(status)) +
                             " (status " + std::to_string(static_cast<int>(status)) + ")");
  }
  app_ = app;
}

IpoptSession::~IpoptSession() {
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  app_ = nullptr;
}

IpoptRun IpoptSession::optimize(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp) { return run(tnlp, false); }

IpoptRun IpoptSession::reoptimize(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp) { return run(tnlp, true); }

IpoptRun IpoptSession::run(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, bool reuse) {
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  IpoptRun result;
  result.status = reuse ? app_->ReOptimizeTNLP(tnlp) : app_->OptimizeTNLP(tnlp);
  result.outcome = ipopt_outcome(result.status);
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->Statistics();
  if (Ipopt::IsValid(stats)) result.iterations = stats->IterationCount();
  return result;
}

IpoptOutcome ipopt_outcome(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return IpoptOutcome::kSolved;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::Diverging_Iterates:
    case Ipopt::User_Requested_Stop:
    case Ipopt::Feasible_Point_Found:
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Maximum_CpuTime_Exceeded:
      return IpoptOutcome::kNotConverged;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
    case Ipopt::Invalid_Number_Detected:
    case Ipopt::Unrecoverable_Exception:
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Insufficient_Memory:
    case Ipopt::Internal_Error:
      return IpoptOutcome::kError;
  }
  return IpoptOutcome::kError;
}

std::string_view ipopt_status_name(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

}  // namespace dockplan::solver::internal
