#include "motion/joint_transcription.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <IpTNLP.hpp>

#include "dockplan/solver/motion/synchronized_profile.hpp"
#include "motion/condensed_nlp.hpp"
#include "motion/full_state_nlp.hpp"
#include "ipopt_application.hpp"

namespace dockplan::solver::internal {
namespace {

std::unique_ptr<IpoptSession> make_session(const TranscriptionSolver::Settings& settings,
                                           bool condensed);

// Condensed problems of different shapes alternate from solve to solve (which joints need rows
// depends on the move): one application per recent shape keeps each one's structures for
// ReOptimizeTNLP instead of rebuilding Ipopt and MUMPS on every change.
constexpr std::size_t kCondensedShapes = 6;

struct CondensedEntry {
  std::unique_ptr<IpoptSession> session;
  Ipopt::SmartPtr<CondensedNlp> nlp;
  bool solved = false;       // nlp has been optimised by session (ReOptimizeTNLP allowed)
  std::uint64_t used = 0;    // for least-recently-used replacement
};

}  // namespace

struct TranscriptionSolver::Impl {
  std::unique_ptr<IpoptSession> session;
  // The last problem's NLP of each formulation, reused when the shape repeats; ReOptimizeTNLP
  // only accepts the TNLP that the application optimised last.
  Ipopt::SmartPtr<FullStateNlp> nlp;
  std::vector<CondensedEntry> condensed;
  std::uint64_t clock = 0;
  Settings settings;

  CondensedEntry& condensed_entry(int dof, int segments, const std::vector<char>& shape,
                                  bool jerk) {
    ++clock;
    for (CondensedEntry& e : condensed) {
      if (e.nlp->same_structure(dof, segments, shape, jerk)) {
        e.used = clock;
        return e;
      }
    }
    if (condensed.size() < kCondensedShapes) {
      condensed.push_back({make_session(settings, true), nullptr, false, 0});
    }
    CondensedEntry& e = *std::min_element(
        condensed.begin(), condensed.end(),
        [](const CondensedEntry& a, const CondensedEntry& b) { return a.used < b.used; });
    e.nlp = new CondensedNlp(dof, segments, shape, jerk);
    e.solved = false;
    e.used = clock;
    return e;
  }

  static void run(IpoptSession& session, const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, bool reuse,
                  TranscriptionSolution* solution) {
    const IpoptRun run = reuse ? session.reoptimize(tnlp) : session.optimize(tnlp);
    solution->ipopt_status = static_cast<int>(run.status);
    // finalize_solution's verdict holds only when the run itself succeeded (it is not called at
    // all when Ipopt fails before iterating).
    solution->converged = solution->converged && run.outcome == IpoptOutcome::kSolved;
    ++solution->solves;
    solution->iterations += run.iterations;
  }
};

namespace {

std::unique_ptr<IpoptSession> make_session(const TranscriptionSolver::Settings& settings,
                                           bool condensed) {
  return std::make_unique<IpoptSession>([&](Ipopt::OptionsList& o) {
    o.SetNumericValue("tol", settings.tolerance);
    // The trajectory is rebuilt from the accelerations, so the dynamics residual becomes the final
    // state's error: hold it tighter than the optimality tolerance.
    o.SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
    o.SetIntegerValue("max_iter", settings.max_iterations);
    // Simple bounds are the joint limits: never relax them, even by round-off.
    o.SetNumericValue("bound_relax_factor", 0.0);
    // A warm start near the optimum: a small fixed barrier schedule beats the adaptive one, whose
    // quality-function search costs more than the iterations it saves on problems this size.
    o.SetStringValue("mu_strategy", "monotone");
    o.SetNumericValue("mu_init", 1e-3);
    // Iterative refinement only when the residual test asks for it: one back-solve fewer per
    // iteration (about 15 % of a warm-started solve here).
    o.SetIntegerValue("min_refinement_steps", 0);
    // MUMPS' default 1000 % workspace over-allocation is page-fault time on every factorisation.
    o.SetIntegerValue("mumps_mem_percent", 5);
    o.SetStringValue("hessian_approximation", settings.exact_hessian ? "exact" : "limited-memory");
    if (condensed) {
      // Each MUMPS call costs a fixed ~0.05 ms beyond its arithmetic here (MUMPS 5.5 sizes its whole
      // save/restore structure on every call), so calls are what a solve spends: start the equality
      // multipliers at zero instead of a least-squares solve of their own. The condensed system is
      // small and well scaled (rad, s): AMD ordering and no MUMPS scaling save the analysis and the
      // per-factorisation scaling pass (about 15 % of the instructions of a solve, measured with
      // callgrind; iterations and T unchanged over the benchmark's cases).
      o.SetNumericValue("constr_mult_init_max", 0.0);
      o.SetIntegerValue("mumps_pivot_order", 0);
      o.SetIntegerValue("mumps_scaling", 0);
    }
  });
}

}  // namespace

TranscriptionSolver::TranscriptionSolver(const Settings& settings) : impl_(new Impl) {
  impl_->settings = settings;
  impl_->session = make_session(settings, false);
}

TranscriptionSolver::~TranscriptionSolver() = default;

bool TranscriptionSolver::condensable(const TranscriptionProblem& p) {
  return p.condense && p.fix_final_q && p.fix_final_v && p.terminal == nullptr &&
         p.knot == nullptr && p.smoothing_weight == 0.0;
}

TranscriptionSolution TranscriptionSolver::solve(const TranscriptionProblem& problem) {
  TranscriptionSolution solution;
  if (problem.jerk_limited &&
      (!condensable(problem) || problem.limits->jerk().size() != problem.limits->dof())) {
    throw std::invalid_argument(
        "jerk-limited transcription needs the condensed formulation and one jerk limit per joint");
  }
  if (condensable(problem)) {
    solution.condensed = true;
    // Rows only where a limit can bind (see initial_rows()); a joint whose solution leaves a
    // limit without rows gets them and the problem solves again, at most twice per joint.
    std::vector<char> row_mask = initial_rows(problem);
    std::vector<int> joint_of_slot;
    std::vector<char> shape;
    const int dof = problem.limits->dof();
    const int segments = static_cast<int>(problem.fractions.size());
    for (;;) {
      shape_of(row_mask, &joint_of_slot, &shape);
      CondensedEntry& entry = impl_->condensed_entry(dof, segments, shape, problem.jerk_limited);
      TranscriptionSolution attempt;
      attempt.condensed = true;
      attempt.solves = solution.solves;
      attempt.iterations = solution.iterations;
      entry.nlp->attach(&problem, &joint_of_slot, &attempt);
      Impl::run(*entry.session, Ipopt::GetRawPtr(entry.nlp), entry.solved, &attempt);
      entry.nlp->attach(nullptr, nullptr, nullptr);
      entry.solved = true;
      attempt.position_rows_joints = static_cast<int>(std::count_if(
          row_mask.begin(), row_mask.end(), [](char m) { return (m & kPositionRows) != 0; }));
      solution = std::move(attempt);
      if (!solution.converged || solution.trajectory.segments() == 0 ||
          !add_rows_for_violations(*problem.limits, solution.trajectory, &row_mask)) {
        return solution;
      }
    }
  }
  const bool reuse = Ipopt::IsValid(impl_->nlp) && impl_->nlp->same_structure(problem);
  if (!reuse) impl_->nlp = new FullStateNlp(problem, impl_->settings.exact_hessian);
  impl_->nlp->attach(&problem, &solution);
  Impl::run(*impl_->session, Ipopt::GetRawPtr(impl_->nlp), reuse, &solution);
  impl_->nlp->attach(nullptr, nullptr);
  return solution;
}

Eigen::VectorXd uniform_fractions(int segments) {
  return Eigen::VectorXd::Constant(segments, 1.0 / segments);
}

Eigen::VectorXd profile_fractions(const SynchronizedProfile& profile, int segments) {
  const double T = profile.duration();
  if (!(T > 0.0)) return uniform_fractions(segments);
  const Eigen::VectorXd switches = JointTrajectory::FromProfile(profile).knots() / T;
  const Eigen::Index intervals = switches.size() - 1;
  // Split the interval with the longest pieces until the count is reached (ties: the earliest).
  std::vector<int> pieces(static_cast<std::size_t>(intervals), 1);
  for (Eigen::Index extra = intervals; extra < segments; ++extra) {
    Eigen::Index best = 0;
    double longest = -1.0;
    for (Eigen::Index j = 0; j < intervals; ++j) {
      const double piece = (switches[j + 1] - switches[j]) / pieces[static_cast<std::size_t>(j)];
      if (piece > longest) longest = piece, best = j;
    }
    ++pieces[static_cast<std::size_t>(best)];
  }
  std::vector<double> fractions;
  for (Eigen::Index j = 0; j < intervals; ++j) {
    const int count = pieces[static_cast<std::size_t>(j)];
    for (int c = 0; c < count; ++c) fractions.push_back((switches[j + 1] - switches[j]) / count);
  }
  return Eigen::Map<Eigen::VectorXd>(fractions.data(), static_cast<Eigen::Index>(fractions.size()));
}

void warm_start(const SynchronizedProfile& profile, TranscriptionProblem* problem) {
  const int n = profile.dof();
  const Eigen::Index N = problem->fractions.size();
  problem->T_start = std::max(profile.duration(), problem->T_min);
  problem->q_start.resize(n, N + 1);
  problem->v_start.resize(n, N + 1);
  double t = 0.0;
  for (Eigen::Index k = 0; k <= N; ++k) {
    profile.sample(t, problem->q_start.col(k).data(), problem->v_start.col(k).data(), nullptr);
    if (k < N) t += problem->fractions[k] * problem->T_start;
  }
}

}  // namespace dockplan::solver::internal
