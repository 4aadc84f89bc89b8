#pragma once
// Preparation motion: from the home configuration (stowed against the DS) to the nominal docking
// pose, time-optimal under the joint limits with the arm kept clear of the DS body and of itself
// along the whole trajectory; when Ipopt finds no such motion, the model's predefined trajectory
// (the paper does the same for heavily restricted home poses).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/motion_input.hpp"

namespace dockplan::solver {

namespace internal {
class TranscriptionSolver;
}

/// Settings of PreparationPlanner; defaults in brackets.
struct PreparationOptions {
  /// Least signed distance of every checked pair along the trajectory, m [kDefaultClearanceM].
  /// A pair already closer at the home or the nominal pose may stay as close as it is there.
  double clearance_m = kDefaultClearanceM;
  int segments = 24;        ///< transcription segments [24]
  /// Ipopt solves [3]: after each one whose dense check finds a pair too close between knots,
  /// that pair's bound at the knots is raised by the shortfall (plus 2 mm) and it solves again.
  int attempts = 3;
  int samples_per_segment = 10;  ///< dense clearance check between knots [10]
  double tolerance = 1e-6;       ///< Ipopt's tol [1e-6]
  int max_iterations = 300;      ///< Ipopt's max_iter [300]
  double limit_margin = 1e-6;    ///< relative shrink of the limits given to Ipopt [1e-6]
  /// The fallback: via points from home to the nominal pose (both excluded), each leg the
  /// analytic synchronized profile rest to rest; see read_predefined_waypoints(). Empty: no
  /// fallback, kNoClearMotion when Ipopt finds nothing.
  std::vector<JointVector> predefined_waypoints;
};

/// What plan() produced.
struct PreparationOutput {
  MotionResult result = MotionResult::kInvalidInput;
  std::string message;           ///< why, when result != kOk; what fell back, when predefined
  bool predefined = false;       ///< true: the trajectory is the predefined fallback
  double duration_s = 0.0;
  JointTrajectory trajectory;
  double min_clearance_m = 0.0;  ///< smallest distance of any pair found by the dense check, m
  int attempts = 0;              ///< Ipopt solves spent
  double solve_ms = 0.0;         ///< wall time of plan(), ms
  LimitCheck limits;
};

/// Plans preparation motions for one chain and clearance model (both must outlive it). Not
/// thread-safe (owns Ipopt state): one per thread.
class PreparationPlanner {
 public:
  PreparationPlanner(const KinematicChain& chain, const ClearanceModel& clearance,
                     const PreparationOptions& options = {});
  ~PreparationPlanner();

  /// Validates both configurations (errors name the field, the joint and the value), solves the
  /// transcription with every checked pair's distance as an inequality at every knot, checks
  /// densely and tightens; falls back to the predefined trajectory. kOk, kInvalidInput, or
  /// kNoClearMotion (message says what failed).
  MotionResult plan(const JointVector& q_home, const JointVector& q_nominal,
                    PreparationOutput* output);

  const PreparationOptions& options() const { return options_; }

 private:
  const KinematicChain& chain_;
  const ClearanceModel& clearance_;
  MotionLimits limits_;
  PreparationOptions options_;
  std::unique_ptr<internal::TranscriptionSolver> solver_;
};

/// Reads a predefined preparation trajectory: YAML `preparation: {waypoints_deg: [[q_0 ..
/// q_{n-1}], ...]}` (deg; m for prismatic joints), each row dof values within the limits.
/// Throws ModelError naming the file, the row and the joint for anything else.
std::vector<JointVector> read_predefined_waypoints(const std::filesystem::path& path,
                                                   const KinematicChain& chain);

/// MoveIt-like naming beside the URDF: `<stem>.preparation.yaml`.
std::filesystem::path default_preparation_file(const std::filesystem::path& urdf);

}  // namespace dockplan::solver
