#pragma once
// Answers a plan query from an analysis (docs/design.md "Data flow" 2): the analysed direction nearest
// the query, its optimal approach paths, the nominal docking pose and the metric at the vehicle's
// current offset. Planner terms, SI; the DDS service converts these to and from its messages.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"

namespace dockplan::planner {

/// Which optimal approach path the nominal docking pose is given for.
enum class NominalPath {
  kInscribed,  ///< centre of the largest circle inside Q: the largest tolerated deviation
  kMec,        ///< centre of Q's minimal enclosing circle (the paper's)
};

/// A request for a plan.
struct PlanQuery {
  double heading_rad = 0.0;  ///< ψ, finite, |ψ| <= 2π
  double pitch_rad = 0.0;    ///< θ, finite, |θ| < π/2
  std::optional<Eigen::Vector2d> offset_m;  ///< the vehicle's current (u, v), m, when known
  NominalPath nominal = NominalPath::kInscribed;
};

enum class PlanStatus {
  kOk,
  kBadRequest,          ///< a query field is NaN/Inf or out of range (message names it)
  kOutsideStudy,        ///< no analysed direction within PlanLookupOptions::max_direction_error_rad
                        ///< (OnDemandPlanner: and beyond its bound)
  kNoGuaranteedRegion,  ///< the direction is analysed but Q is empty: no optimal path, no pose
  kInternalError,
  kBusy,                ///< OnDemandPlanner: the direction is within its bound but the solver has
                        ///< no room for it now; asking again later can succeed
};
std::string_view to_string(PlanStatus status);

/// The nominal docking pose: a docking pose of the grid path nearest the chosen optimal path.
struct NominalDockingPose {
  double u_m = 0.0;  ///< the grid path the pose belongs to, m
  double v_m = 0.0;
  std::vector<double> q;    ///< joint positions, rad (m), in Analysis::joint_names order
  double s_m = 0.0;         ///< along-path parameter of the grasp point, m
  Eigen::Isometry3d X_DT = Eigen::Isometry3d::Identity();  ///< TCP in the DS frame
};

/// The dockability metric at the vehicle's current offset (nearest grid path).
struct OffsetAssessment {
  double u_m = 0.0;  ///< the grid path assessed, m
  double v_m = 0.0;
  bool on_grid = false;           ///< the offset lies within the analysed grid (± half a step)
  double metric_mps = 0.0;        ///< m there, m/s (0 off the grid)
  bool in_guaranteed_region = false;  ///< m >= v_th there
};

/// The answer to one PlanQuery. Fields past `message` are meaningful only when status is kOk or
/// kNoGuaranteedRegion (then without optimal paths and pose).
struct PlanAnswer {
  PlanStatus status = PlanStatus::kInternalError;
  std::string message;  ///< empty when kOk
  double heading_rad = 0.0;  ///< the analysed direction used
  double pitch_rad = 0.0;
  double direction_error_rad = 0.0;  ///< angle between the queried and the analysed direction
  /// The direction used was analysed on demand (for this query, or for an earlier one and kept
  /// in the on-demand cache), not by the study. PlanLookup alone never sets it.
  bool solved_on_demand = false;
  std::optional<OptimalPath> mec;
  std::optional<OptimalPath> inscribed;
  std::optional<NominalDockingPose> nominal;
  std::optional<OffsetAssessment> at_offset;  ///< when the query gave an offset
  double v_th_mps = 0.0;
  std::vector<std::string> joint_names;
  std::string model_name;  ///< provenance
  std::string model_sha256;
  std::string study_name;
};

/// Settings of PlanLookup; defaults in brackets.
struct PlanLookupOptions {
  /// Largest angle between a queried and the nearest analysed direction that is still answered
  /// from the analysis, rad [5° = 0.0873]. Farther queries get kOutsideStudy.
  double max_direction_error_rad = 0.0872664626;
};

/// Looks plans up in one analysis. Holds references: analysis and chain must outlive it.
/// answer() is const and thread-safe; it allocates only for the answer's strings and vectors.
class PlanLookup {
 public:
  /// chain: the model the analysis is for (its TCP pose is FK of the nominal q). Throws
  /// std::invalid_argument when the chain's dof differs from the analysis's joint count or
  /// options are out of range.
  PlanLookup(const Analysis& analysis, const solver::KinematicChain& chain,
             const PlanLookupOptions& options = {});

  PlanAnswer answer(const PlanQuery& query) const;

  /// Why the query is bad ("pitch_rad = 1.6: ..."), or empty when it is valid.
  static std::string validate(const PlanQuery& query);

  const Analysis& analysis() const { return analysis_; }
  const PlanLookupOptions& options() const { return options_; }

  /// The analysed direction nearest (heading, pitch), rad: its index in analysis().directions
  /// (-1 when there is none) and the angle to it, rad.
  std::pair<int, double> nearest(double heading_rad, double pitch_rad) const;

 private:
  /// Index of the analysed direction nearest d, and the angle to it.
  std::pair<int, double> nearest_direction(const Eigen::Vector3d& d) const;
  void fill_paths(const DirectionAnalysis& direction, const PlanQuery& query,
                  PlanAnswer* answer) const;

  const Analysis& analysis_;
  const solver::KinematicChain& chain_;
  PlanLookupOptions options_;
  std::vector<Eigen::Vector3d> directions_d_;  // unit travel direction of each analysed direction
};

}  // namespace dockplan::planner
