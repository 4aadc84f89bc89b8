// analysis.json reading (format dockplan.analysis/1, as write_analysis_json writes it). Every
// field is checked for presence and type, every array's size against the grid, and errors name
// the field ("directions[2].poses[17]: ...").

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dockplan/planner/analysis_files.hpp"

namespace dockplan::planner {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw AnalysisFileError(origin_ + ": " + field + ": " + what);
  }

  const json& at(const json& object, const std::string& key, const std::string& where) const {
    if (!object.is_object()) fail(where.empty() ? "(top level)" : where, "is not an object");
    const auto it = object.find(key);
    if (it == object.end()) fail(where + key, "missing");
    return *it;
  }

  template <class T>
  T get(const json& object, const std::string& key, const std::string& where) const {
    const json& value = at(object, key, where);
    if constexpr (std::is_same_v<T, bool>) {
      if (!value.is_boolean()) fail(where + key, "is " + type_of(value) + ", expected true or false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!value.is_string()) fail(where + key, "is " + type_of(value) + ", expected a string");
    } else if constexpr (std::is_integral_v<T>) {
      if (!value.is_number_integer()) fail(where + key, "is " + type_of(value) + ", expected an integer");
    } else {
      if (!value.is_number()) fail(where + key, "is " + type_of(value) + ", expected a number");
    }
    return value.get<T>();
  }

  // A number or null (the writer's NaN/inf), null read as null_value.
  double finite(const json& value, const std::string& field) const {
    if (!value.is_number()) fail(field, "is " + type_of(value) + ", expected a finite number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(field, "is " + value.dump() + ", expected a finite number");
    return x;
  }

  double number(const json& value, const std::string& field, double null_value) const {
    if (value.is_null()) return null_value;
    if (!value.is_number()) fail(field, "is " + type_of(value) + ", expected a number or null");
    return value.get<double>();
  }

  const json& array(const json& object, const std::string& key, std::size_t size,
                    const std::string& where) const {
    const json& value = at(object, key, where);
    if (!value.is_array()) fail(where + key, "is " + type_of(value) + ", expected an array");
    if (value.size() != size) {
      fail(where + key, "has " + std::to_string(value.size()) + " values, expected " + std::to_string(size));
    }
    return value;
  }

  std::vector<double> numbers(const json& object, const std::string& key, std::size_t size,
                              const std::string& where, double null_value = kNaN) const {
    const json& values = array(object, key, size, where);
    std::vector<double> out;
    out.reserve(size);
    for (std::size_t k = 0; k < size; ++k) {
      out.push_back(number(values[k], where + key + "[" + std::to_string(k) + "]", null_value));
    }
    return out;
  }

  std::vector<int> integers(const json& object, const std::string& key, std::size_t size,
                            const std::string& where, int lowest, int highest) const {
    const json& values = array(object, key, size, where);
    std::vector<int> out;
    out.reserve(size);
    for (std::size_t k = 0; k < size; ++k) {
      const std::string field = where + key + "[" + std::to_string(k) + "]";
      if (!values[k].is_number_integer()) fail(field, "is " + type_of(values[k]) + ", expected an integer");
      const long long v = values[k].get<long long>();
      if (v < lowest || v > highest) {
        fail(field, std::to_string(v) + " is outside [" + std::to_string(lowest) + ", " +
                        std::to_string(highest) + "]");
      }
      out.push_back(static_cast<int>(v));
    }
    return out;
  }

  std::optional<OptimalPath> optimal(const json& object, const std::string& key,
                                     const std::string& where) const {
    const json& value = at(object, key, where);
    if (value.is_null()) return std::nullopt;
    const std::string inner = where + key + ".";
    return OptimalPath{.u_m = get<double>(value, "u_m", inner),
                       .v_m = get<double>(value, "v_m", inner),
                       .radius_m = get<double>(value, "radius_m", inner),
                       .guaranteed_offset_m = get<double>(value, "guaranteed_offset_m", inner),
                       .in_region = get<bool>(value, "in_region", inner)};
  }

  RegionMap region(const json& object, const std::string& key, std::size_t size,
                   const std::string& where) const {
    const json& value = at(object, key, where);
    const std::string inner = where + key + ".";
    RegionMap map;
    map.count = get<int>(value, "count", inner);
    const json& components = at(value, "components", inner);
    if (!components.is_array()) fail(inner + "components", "is " + type_of(components) + ", expected an array");
    for (std::size_t c = 0; c < components.size(); ++c) {
      const std::string at_c = inner + "components[" + std::to_string(c) + "].";
      const json& comp = components[c];
      map.components.push_back({.path_count = get<int>(comp, "path_count", at_c),
                                .u_min_m = get<double>(comp, "u_min_m", at_c),
                                .u_max_m = get<double>(comp, "u_max_m", at_c),
                                .v_min_m = get<double>(comp, "v_min_m", at_c),
                                .v_max_m = get<double>(comp, "v_max_m", at_c),
                                .centroid_u_m = get<double>(comp, "centroid_u_m", at_c),
                                .centroid_v_m = get<double>(comp, "centroid_v_m", at_c)});
    }
    map.label = integers(value, "labels", size, inner, -1, static_cast<int>(map.components.size()) - 1);
    return map;
  }

  DirectionAnalysis direction(const json& d, int n, int dof, const std::string& where) const {
    DirectionAnalysis out;
    const auto paths = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    out.direction = {get<double>(d, "heading_deg", where), get<double>(d, "pitch_deg", where)};
    out.offsets_m = numbers(d, "offsets_m", static_cast<std::size_t>(n), where);
    out.pose_count = integers(d, "pose_count", paths, where, 0, std::numeric_limits<int>::max());
    out.metric_mps = numbers(d, "metric_mps", paths, where);
    out.first_pose.assign(1, 0);
    for (int count : out.pose_count) out.first_pose.push_back(out.first_pose.back() + count);
    const auto pose_total = static_cast<std::size_t>(out.first_pose.back());
    const json& rows = at(d, "poses", where);
    if (!rows.is_array() || rows.size() != pose_total) {
      fail(where + "poses", "has " + (rows.is_array() ? std::to_string(rows.size()) + " rows" : type_of(rows)) +
                                ", pose_count sums to " + std::to_string(pose_total));
    }
    const std::vector<double> clearance = numbers(d, "pose_clearance_m", pose_total, where, kInf);
    const std::vector<double> manipulability = numbers(d, "pose_manipulability", pose_total, where);
    out.poses.reserve(pose_total);
    std::size_t path = 0;
    for (std::size_t p = 0; p < pose_total; ++p) {
      const std::string field = where + "poses[" + std::to_string(p) + "]";
      const json& row = rows[p];
      if (!row.is_array() || static_cast<int>(row.size()) != 3 + dof) {
        fail(field, "has " + (row.is_array() ? std::to_string(row.size()) + " values" : type_of(row)) +
                        ", expected i, j, s and " + std::to_string(dof) + " joints");
      }
      while (static_cast<int>(p) >= out.first_pose[path + 1]) ++path;
      AnalyzedPose pose;
      if (!row[0].is_number_integer() || !row[1].is_number_integer()) {
        fail(field, "starts with " + row[0].dump() + ", " + row[1].dump() + ", expected the integers i, j");
      }
      const long long i = row[0].get<long long>();
      const long long j = row[1].get<long long>();
      if (i < 0 || i >= n || j < 0 || j >= n || i * n + j != static_cast<long long>(path)) {
        fail(field, "is for path (" + row[0].dump() + ", " + row[1].dump() + "), but pose_count puts it on path (" +
                        std::to_string(path / static_cast<std::size_t>(n)) + ", " +
                        std::to_string(path % static_cast<std::size_t>(n)) + ")");
      }
      pose.i = static_cast<int>(i);
      pose.j = static_cast<int>(j);
      // A docking pose is finite: null (NaN or Inf when written) is a corrupt file, not a value.
      pose.s_m = finite(row[2], field + "[2] (s)");
      pose.q.resize(dof);
      for (int k = 0; k < dof; ++k) pose.q[k] = finite(row[3 + k], field + "[" + std::to_string(3 + k) + "]");
      pose.clearance_m = clearance[p];
      pose.manipulability = manipulability[p];
      out.poses.push_back(std::move(pose));
    }
    out.best_pose = integers(d, "nominal_pose", paths, where, -1, static_cast<int>(pose_total) - 1);
    out.feasible = region(d, "feasible_region", paths, where);
    out.guaranteed = region(d, "guaranteed_region", paths, where);
    const json& optimal_paths = at(d, "optimal", where);
    out.mec = optimal(optimal_paths, "mec", where + "optimal.");
    out.inscribed = optimal(optimal_paths, "inscribed", where + "optimal.");
    out.manipulability_spearman = number(at(d, "manipulability_spearman", where),
                                         where + "manipulability_spearman", kNaN);
    return out;
  }

  Study study(const json& s, const json& directions) const {
    Study study;
    const std::string where = "study.";
    study.name = get<std::string>(s, "name", where);
    const json& grid = at(s, "grid", where);
    study.grid = {.extent_m = get<double>(grid, "extent_m", "study.grid."),
                  .step_m = get<double>(grid, "step_m", "study.grid."),
                  .n = get<int>(grid, "n", "study.grid.")};
    study.d_th_m = get<double>(s, "d_th_m", where);
    study.v_th_mps = get<double>(s, "v_th_mps", where);
    const auto mode = get<std::string>(s, "orientation_mode", where);
    if (mode != "full" && mode != "axis") fail("study.orientation_mode", "'" + mode + "': must be full or axis");
    study.mode = mode == "full" ? solver::OrientationMode::kFull : solver::OrientationMode::kAxis;
    study.collision_checking = get<bool>(s, "collision_checking", where);
    study.clearance_m = get<double>(s, "clearance_m", where);
    study.vehicle_roll_rad = get<double>(s, "vehicle_roll_rad", where);
    const auto policy = get<std::string>(s, "branch_policy", where);
    if (policy != "best" && policy != "continuity") {
      fail("study.branch_policy", "'" + policy + "': must be best or continuity");
    }
    study.branch_policy = policy == "best" ? BranchPolicy::kBest : BranchPolicy::kContinuity;
    study.acceleration_aware = get<bool>(s, "acceleration_aware", where);
    study.reference_link = get<std::string>(s, "reference_link", where);
    // The study lists its directions in rad; each entry of directions[] has them in degrees as
    // the study file gave them, which is what Study keeps. They must agree.
    const json& listed = at(s, "directions", where);
    if (!listed.is_array() || listed.size() != directions.size()) {
      fail("study.directions", "has " + (listed.is_array() ? std::to_string(listed.size()) : type_of(listed)) +
                                   " entries, directions[] has " + std::to_string(directions.size()));
    }
    constexpr double kDegree = std::numbers::pi / 180.0;
    for (std::size_t k = 0; k < listed.size(); ++k) {
      const std::string at_k = "study.directions[" + std::to_string(k) + "].";
      const std::string of_k = "directions[" + std::to_string(k) + "].";
      const StudyDirection d{get<double>(directions[k], "heading_deg", of_k),
                             get<double>(directions[k], "pitch_deg", of_k)};
      const double heading_rad = get<double>(listed[k], "heading_rad", at_k);
      const double pitch_rad = get<double>(listed[k], "pitch_rad", at_k);
      if (std::abs(heading_rad - d.heading_deg * kDegree) > 1e-9 || std::abs(pitch_rad - d.pitch_deg * kDegree) > 1e-9) {
        fail(at_k.substr(0, at_k.size() - 1), "(" + std::to_string(heading_rad) + ", " + std::to_string(pitch_rad) +
                                                  ") rad is not " + of_k + " (" + std::to_string(d.heading_deg) +
                                                  ", " + std::to_string(d.pitch_deg) + ") deg");
      }
      study.directions.push_back(d);
    }
    // The service re-analyses with this study (on-demand directions): it obeys a study file's
    // rules.
    try {
      validate_study(study, origin_, where);
    } catch (const StudyError& e) {
      throw AnalysisFileError(e.what());
    }
    return study;
  }

  PoseSearch pose_search(const json& object) const {
    PoseSearch search;
    search.seed_spacing_m = get<double>(object, "seed_spacing_m", "pose_search.");
    search.multistart_seeds = get<int>(object, "multistart_seeds", "pose_search.");
    search.max_sweeps = get<int>(object, "max_sweeps", "pose_search.");
    if (!(search.seed_spacing_m > 0.0 && std::isfinite(search.seed_spacing_m))) {
      fail("pose_search.seed_spacing_m", "is " + std::to_string(search.seed_spacing_m) + ", must be > 0");
    }
    if (search.multistart_seeds < 1) {
      fail("pose_search.multistart_seeds", "is " + std::to_string(search.multistart_seeds) + ", must be >= 1");
    }
    if (search.max_sweeps < 0) {
      fail("pose_search.max_sweeps", "is " + std::to_string(search.max_sweeps) + ", must be >= 0");
    }
    return search;
  }

  Analysis read(std::istream& in) const {
    json root;
    try {
      root = json::parse(in);
    } catch (const json::exception& e) {
      fail("json", e.what());
    }
    const auto format = get<std::string>(root, "format", "");
    if (format != kAnalysisFormat) fail("format", "'" + format + "' is not " + kAnalysisFormat);
    Analysis analysis;
    const json& model = at(root, "model", "");
    analysis.model_name = get<std::string>(model, "name", "model.");
    analysis.model_sha256 = get<std::string>(model, "sha256", "model.");
    analysis.limits_sha256 = get<std::string>(model, "limits_sha256", "model.");
    const json& joints = at(model, "joint_names", "model.");
    if (!joints.is_array()) fail("model.joint_names", "is " + type_of(joints) + ", expected an array");
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (!joints[k].is_string()) fail("model.joint_names[" + std::to_string(k) + "]", "is not a string");
      analysis.joint_names.push_back(joints[k].get<std::string>());
    }
    const json& directions = at(root, "directions", "");
    if (!directions.is_array()) fail("directions", "is " + type_of(directions) + ", expected an array");
    analysis.study = study(at(root, "study", ""), directions);
    // Files written before the search was recorded used the defaults.
    if (root.is_object() && root.contains("pose_search")) analysis.search = pose_search(root["pose_search"]);
    const int dof = static_cast<int>(analysis.joint_names.size());
    for (std::size_t k = 0; k < directions.size(); ++k) {
      analysis.directions.push_back(
          direction(directions[k], analysis.study.grid.n, dof, "directions[" + std::to_string(k) + "]."));
    }
    return analysis;
  }

 private:
  static std::string type_of(const json& value) { return value.type_name(); }

  std::string origin_;
};

}  // namespace

Analysis read_analysis_json(std::istream& in, const std::string& origin) { return Reader(origin).read(in); }

Analysis read_analysis_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw AnalysisFileError(path.string() + ": cannot be opened");
  return read_analysis_json(in, path.string());
}

}  // namespace dockplan::planner
