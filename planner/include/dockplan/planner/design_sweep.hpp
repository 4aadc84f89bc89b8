#pragma once
// An arm-design sweep (docs/design-sweeps.md): candidates made from a base model by varying joint
// origins, joint limits and the mount pose, each analysed with one study, compared by guaranteed
// offset against a cost. Distribution (one process, MPI ranks, Slurm array shards) lives in apps/;
// everything here gives the same bytes however the candidates were shared out.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/study.hpp"

namespace dockplan::planner {

/// Thrown for a sweep file that cannot be used, before any analysis runs; what() names the file,
/// the key and the value, e.g. "quick.yaml: parameters[1].joint = elbo: no such joint (joints: …)".
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What one sweep parameter changes in the base model.
enum class SweepTarget {
  kOriginX, kOriginY, kOriginZ,           ///< a joint's <origin xyz> component, m
  kOriginRoll, kOriginPitch, kOriginYaw,  ///< a joint's <origin rpy> component, rad
  kLowerLimit, kUpperLimit,               ///< a movable joint's position limit, rad (m)
  kVelocityLimit,                         ///< a movable joint's velocity limit, rad/s (m/s)
  kAccelerationLimit,                     ///< joint_limits.yaml max_acceleration, rad/s² (m/s²)
};

/// One varied quantity. Values are held in SI; the file gives them in the unit its key names.
struct SweepParameter {
  std::string name;   ///< column name in sweep.csv, e.g. "mount.origin.x_m" [derived]
  std::string joint;  ///< joint of the base URDF it changes (`mount:` names the mount joint)
  SweepTarget target = SweepTarget::kOriginX;
  std::vector<double> values;       ///< the listed values (grid sampling), SI
  double lower = 0.0, upper = 0.0;  ///< bounds (sobol / latin_hypercube sampling), SI
  std::string unit;                 ///< the file's unit: m, deg, deg_s, deg_s2, m_s, m_s2
  double to_file_unit = 1.0;        ///< SI value × this = value in the file's unit
};

/// How candidates are drawn from the parameters.
enum class SweepSampling {
  kGrid,            ///< every combination of the listed values, the first parameter slowest
  kSobol,           ///< `count` points of the Sobol sequence (Boost.Random) over the bounds box
  kLatinHypercube,  ///< `count` stratified points, one per stratum in each dimension, seeded
};

/// The cost a sweep minimises against the guaranteed offset (the Pareto front's second axis).
enum class SweepCost {
  kLinkLength,      ///< link_length_m: sum of |origin xyz| of the joints from reference to tip, m
  kJointSpeedSum,   ///< joint_speed_sum: sum of the movable joints' velocity limits, rad/s (m/s)
};

/// Which optimal approach path's guaranteed offset a candidate is ranked by (worst over the
/// study's directions).
enum class SweepObjective { kInscribed, kMec };

/// A validated sweep file. Every candidate it describes is checked when it is loaded (joint
/// names, value ranges, the limits file a parameter needs), so a bad sweep fails before any work.
struct DesignSweep {
  std::filesystem::path file;          ///< the sweep file as given
  std::string sha256;                  ///< of the sweep file's bytes (shards and merge check it)
  std::string name;                    ///< [file stem]
  std::filesystem::path model;         ///< base URDF (relative paths are from the sweep file)
  std::filesystem::path study_file;    ///< study YAML (likewise)
  Study study;                         ///< as loaded from study_file
  std::vector<SweepParameter> parameters;
  SweepSampling sampling = SweepSampling::kGrid;
  int count = 0;              ///< candidates for sobol / latin_hypercube
  std::uint64_t seed = 1;     ///< latin_hypercube's seed; Sobol points skipped before the first
  SweepObjective objective = SweepObjective::kInscribed;
  SweepCost cost = SweepCost::kLinkLength;
  /// The candidates' parameter values, SI, one row per candidate in candidate order.
  std::vector<std::vector<double>> candidates;
};

/// Reads and validates a sweep file (keys in docs/design-sweeps.md). Throws SweepError naming
/// the file, the key and the value; StudyError / ModelError from the study and the base model.
DesignSweep load_sweep(const std::filesystem::path& path);

/// "c0007": the candidate's id, the name of its folder under candidates/.
std::string candidate_id(std::size_t index);

/// Writes candidate index's model (URDF, joint_limits.yaml and SRDF under the base model's file
/// names) into dir, so `dockplan analyze --model dir/<stem>.urdf` re-runs it alone. Returns the
/// URDF's path.
std::filesystem::path write_candidate_model(const DesignSweep& sweep, std::size_t index,
                                            const std::filesystem::path& dir);

/// The guaranteed offsets of one direction of a candidate.
struct CandidateDirection {
  StudyDirection direction;
  int feasible_paths = 0;
  int guaranteed_paths = 0;       ///< |Q|
  double mec_offset_m = 0.0;      ///< guaranteed offset at the MEC centre (0 when Q is empty)
  double inscribed_offset_m = 0.0;  ///< at the largest inscribed circle's centre
  double best_metric_mps = 0.0;   ///< largest m(P) of the direction
};

/// What the sweep keeps of one candidate's analysis.
struct CandidateResult {
  std::size_t index = 0;
  std::vector<double> values;  ///< parameter values, SI
  std::string model_sha256;
  std::vector<CandidateDirection> directions;
  int feasible_paths = 0;                       ///< summed over directions
  double mec_worst_m = 0.0, mec_mean_m = 0.0;   ///< over directions
  double inscribed_worst_m = 0.0, inscribed_mean_m = 0.0;
  double best_metric_mps = 0.0;                 ///< over directions
  double cost = 0.0;                            ///< the sweep's cost of this candidate

  double objective(SweepObjective which) const {
    return which == SweepObjective::kMec ? mec_worst_m : inscribed_worst_m;
  }
};

/// How one candidate is analysed.
struct CandidateOptions {
  int threads = 0;       ///< analysis threads (0: every core) [0]
  bool use_cache = true; ///< reuse / store the analysis in the content-addressed cache [true]
  /// Called with one line per finished step; may be empty.
  std::function<void(std::string_view)> progress;
};

/// Writes candidate index's model into out/candidates/<id>/, analyses it (or restores the cached
/// analysis) into out/candidates/<id>/analysis/, and returns its result.
CandidateResult analyze_candidate(const DesignSweep& sweep, std::size_t index, const std::filesystem::path& out,
                                  const CandidateOptions& options);

/// The result as the sweep's files and messages carry it (one JSON object; from_json inverts it
/// exactly: numbers in shortest round-trip form).
nlohmann::json candidate_result_to_json(const DesignSweep& sweep, const CandidateResult& result);
CandidateResult candidate_result_from_json(const DesignSweep& sweep, const nlohmann::json& json,
                                           const std::string& origin);

/// Indices of the candidates on the Pareto front: no other candidate has an objective at least
/// as large and a cost at least as small with one of them strictly better. Ascending cost.
std::vector<std::size_t> pareto_front(const std::vector<CandidateResult>& results, SweepObjective objective);

/// The best candidate: largest objective, then smallest cost, then lowest index.
std::size_t best_candidate(const std::vector<CandidateResult>& results, SweepObjective objective);

/// Writes sweep.json (`dockplan.sweep/1`), sweep.csv, sweep.svg (objective vs cost, the front
/// highlighted) and best/ (a copy of the best candidate's folder) into out. results must hold
/// every candidate once, in candidate order. The bytes depend only on the sweep and the results.
void write_sweep_outputs(const DesignSweep& sweep, const std::vector<CandidateResult>& results,
                         const std::filesystem::path& out);

/// A shard of a sweep (a Slurm array task's share): candidates k-1, k-1+n, k-1+2n, … of n shards.
struct SweepShard {
  int k = 1;  ///< 1 … n
  int n = 1;
};
/// Parses "K/N"; throws SweepError naming the flag and the value.
SweepShard parse_shard(std::string_view text, std::string_view flag);
/// The candidates of shard, ascending.
std::vector<std::size_t> shard_candidates(const DesignSweep& sweep, SweepShard shard);
/// "shard-0003-of-0008.json".
std::string shard_file_name(SweepShard shard);
/// Writes the shard's results (with the sweep file's path and hash) into out/shards/.
void write_shard(const DesignSweep& sweep, SweepShard shard, const std::vector<CandidateResult>& results,
                 const std::filesystem::path& out);
/// Reads every shard file in out/shards/, checks that they belong to one sweep file (reloaded
/// from the path they record; its hash must match) and hold every candidate exactly once, and
/// returns the sweep and the results in candidate order. Throws SweepError naming the shard
/// file and the candidate that is missing or duplicated.
std::pair<DesignSweep, std::vector<CandidateResult>> merge_shards(const std::filesystem::path& out);

}  // namespace dockplan::planner
