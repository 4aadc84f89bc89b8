#pragma once
// The files an analysis writes (docs/design.md "File formats"): analysis.json (`dockplan.analysis/1`),
// summary.txt, dockability.svg (a panel per direction, the paper's Fig. 4) and
// direction_<heading>_<pitch>.svg (guaranteed region and optimal paths, the paper's Fig. 5).

#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "dockplan/planner/analysis.hpp"

namespace dockplan::planner {

/// The format name analysis.json carries in its `format` field.
inline constexpr const char* kAnalysisFormat = "dockplan.analysis/1";

/// The study as analysis.json records it: SI units (rad, m, m/s), every field explicit. Also the
/// canonical form the cache key hashes, so a reworded file that means the same study still hits.
nlohmann::json study_to_json(const Study& study);

/// The pose search as analysis.json records it (`pose_search`): seed_spacing_m,
/// multistart_seeds, max_sweeps. Also hashed into the cache key.
nlohmann::json pose_search_to_json(const PoseSearch& search);

/// analysis.json text: `format`, `model` (name, sha256, limits_sha256, joint_names), `study`,
/// `pose_search`,
/// `directions[]` with heading_deg, pitch_deg, offsets_m, pose_count, metric_mps, poses (rows
/// [i, j, s, q_0 … q_{k-1}]), pose_clearance_m, pose_manipulability, nominal_pose (index into
/// poses per path, -1 where infeasible), feasible_region and guaranteed_region (count, labels,
/// components), optimal {mec, inscribed} (each {u_m, v_m, radius_m, guaranteed_offset_m,
/// in_region} or null when Q is empty), manipulability_spearman (null when undefined). Numbers
/// in shortest round-trip form, so equal analyses give byte-identical files.
void write_analysis_json(const Analysis& analysis, std::ostream& out);

/// Thrown for an analysis.json that cannot be used; what() names the origin, the field and what
/// is wrong, e.g. "run/analysis.json: directions[1].metric_mps: has 24 values, expected 25".
class AnalysisFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads what write_analysis_json wrote: every field of Analysis, so writing the result again
/// gives the same bytes. null numbers (the writer's NaN/±inf) read as NaN, except
/// pose_clearance_m (+inf: not checked). Checks the format tag, every field's presence and type,
/// every per-path array's size against the grid, pose rows against the joint count, nominal
/// pose indices and region labels against their ranges, and that the study's directions are
/// the directions' (the study lists them in rad, each direction in degrees as given). Fields
/// not named in the format are ignored. Throws AnalysisFileError naming origin and field.
Analysis read_analysis_json(std::istream& in, const std::string& origin);
/// The same from a file; origin is the path.
Analysis read_analysis_file(const std::filesystem::path& path);

/// The table a person reads: per direction feasible and guaranteed paths, both optimal paths and
/// their guaranteed offsets, the manipulability correlation.
std::string summary_text(const Analysis& analysis);

/// Fig. 4: one panel per direction (headings across, pitches down), grey where no docking pose,
/// red → green by m(P) with a legend; the guaranteed region outlined.
std::string dockability_svg(const Analysis& analysis);

/// Fig. 5 for direction d: m(P) map, the guaranteed-region contour, both optimal points with
/// their circles.
std::string direction_svg(const Analysis& analysis, std::size_t d);

/// "direction_<heading>_<pitch>.svg", degrees as the study gave them (e.g. direction_180_-15.svg).
std::string direction_figure_name(const StudyDirection& direction);

/// Writes every file above into dir (created when missing); returns their names, in order.
/// Throws std::runtime_error naming the file when one cannot be written.
std::vector<std::string> write_analysis_files(const Analysis& analysis, const std::filesystem::path& dir);

}  // namespace dockplan::planner
