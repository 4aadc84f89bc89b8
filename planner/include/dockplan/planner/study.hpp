#pragma once
// A dockability study: which approach directions, which grid of paths, which thresholds
// (docs/design.md "Words"). Loaded from YAML in degrees and metres; held here in SI.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {

/// Thrown for a study file that cannot be used; what() names the file, the key and the value,
/// e.g. "quick.yaml: grid.step_m = -0.1: must be > 0".
class StudyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a path with several docking poses is scored (docs/design.md "Words", the dockability metric).
enum class BranchPolicy {
  kBest,        ///< each pose of P; each neighbour uses its fastest-to-reach pose; best pose of P
  kContinuity,  ///< one pose per path, continued from its neighbour (the paper's)
};
std::string_view to_string(BranchPolicy policy);

/// The square grid of approach paths on the projection plane: offsets -extent … +extent in steps
/// of step, the same for u (along h, index i) and v (along w, index j). Flat index i·n + j.
struct PathGrid {
  double extent_m = 0.0;  ///< half-width of the grid, m (> 0)
  double step_m = 0.0;    ///< spacing of neighbouring paths, m (> 0; 2·extent/step an integer)
  int n = 0;              ///< paths per side: 2·extent/step + 1

  double offset(int k) const { return -extent_m + step_m * k; }
  int flat(int i, int j) const { return i * n + j; }
  int size() const { return n * n; }
};

/// One approach direction of a study, in degrees as the study file gives it (kept verbatim so
/// file names and tables show 180, not 179.99999) and in radians.
struct StudyDirection {
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
};

/// A validated study. Every field is checked by load_study(); defaults in brackets.
struct Study {
  std::string name;                      ///< [file stem]
  std::vector<StudyDirection> directions;  ///< heading-major order: for each heading, each pitch
  PathGrid grid;
  double d_th_m = 0.0;    ///< safety distance: neighbours A with d_AP < d_th count, m (> step)
  double v_th_mps = 0.0;  ///< guaranteed-region threshold on m(P), m/s (>= 0)
  solver::OrientationMode mode = solver::OrientationMode::kFull;  ///< [full]
  bool collision_checking = false;  ///< check clearance arm–DS and arm–arm [false]
  double clearance_m = 0.02;        ///< least allowed distance when checking, m [0.02]
  double vehicle_roll_rad = 0.0;    ///< vehicle roll φ, rad [0]
  BranchPolicy branch_policy = BranchPolicy::kBest;  ///< [best]
  bool acceleration_aware = false;  ///< t_AP from the rest-to-rest time-optimal profile [false]
  std::string reference_link = "base_link";  ///< link whose origin is the DS reference point
  std::string root_link;  ///< root of the arm's chain [""]: the URDF's root link
  std::string tip_link;   ///< tip (TCP) of the arm's chain [""]: the only leaf below the root
};

/// Reads and validates a study file. YAML keys (units in the names):
///   name: quick                       # optional
///   directions:
///     heading_deg: [180, 210]         # a list, or {from: 135, to: 225, step: 15}
///     pitch_deg: {from: 0, to: 15, step: 15}
///   grid: {extent_m: 1.2, step_m: 0.1}
///   d_th_m: 0.25
///   v_th_mps: 0.15
///   orientation_mode: full            # full | axis
///   collision_checking: false
///   clearance_m: 0.02
///   vehicle_roll_deg: 0
///   branch_policy: best               # best | continuity
///   acceleration_aware: false
///   reference_link: base_link
///   root_link: ds_body                # optional: the chain's root and tip in the URDF
///   tip_link: tcp
/// Throws StudyError naming the file, the key and the value for a missing file, malformed YAML,
/// a missing or unknown key, a wrong type, a non-positive step, an extent that is not a whole
/// number of steps, d_th not above the grid step, or an out-of-range angle.
Study load_study(const std::filesystem::path& path);

/// The same from YAML text; `origin` names the source in error messages.
Study parse_study(const std::string& yaml_text, const std::string& origin);

/// The rules every study obeys, wherever it comes from (a study file, the `study` an
/// analysis.json embeds): at least one direction, headings within [-360, 360] deg, pitches within
/// (-90, 90) deg, 0 < grid.extent_m <= 100 m, grid.step_m > 0 dividing 2 extent into at most 2000
/// whole steps, grid.n = 2 extent / step + 1, step < d_th_m <= extent, at most 5e7 paths and 1e10
/// metric neighbour visits in all, v_th_mps and clearance_m finite and >= 0, |vehicle_roll_rad|
/// <= π, a reference link. Throws StudyError "<origin>: <prefix><key> = <value>: <rule>".
void validate_study(const Study& study, const std::string& origin, const std::string& prefix = "");

/// The DS reference point: the origin of study.reference_link in the chain's root frame. Throws
/// std::invalid_argument naming the study key and the links fixed to the root when the link is
/// not one of them.
Eigen::Vector3d study_reference_point(const Study& study, const solver::KinematicChain& chain);

/// The largest grid.extent_m a study may have on chain, m: twice the farthest offset at which a
/// path can still pass within the arm's sound reach bound (solver::reach_upper_bound) of its first
/// joint, seen from the study's reference point. Throws std::invalid_argument when the chain has
/// no reference link of that name.
double study_extent_bound(const Study& study, const solver::KinematicChain& chain);

/// Refuses a study whose grid.extent_m exceeds study_extent_bound(study, chain): StudyError
/// naming origin, <prefix>grid.extent_m, its value and the bound.
void check_study_reach(const Study& study, const solver::KinematicChain& chain, const std::string& origin,
                       const std::string& prefix = "");

}  // namespace dockplan::planner
