#include "dockplan/planner/study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "dockplan/solver/kinematics/reach.hpp"

namespace dockplan::planner {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// Upper bounds on the study's size keys (each refusal names the key, the value and the bound).
constexpr double kMaxExtentM = 100.0;
constexpr double kMaxPaths = 5e7;              // directions x n^2: each one an IK solve
constexpr double kMaxNeighbourVisits = 1e10;   // paths x (2 d_th / step + 1)^2: the metric's loop
constexpr double kMaxIntervals = 2000.0;       // grid steps a side (2001 paths)

// 2 extent / step + 1 when that is a whole number of at most kMaxIntervals steps, else 0.
int grid_size(double extent_m, double step_m) {
  if (!(extent_m > 0.0 && step_m > 0.0 && std::isfinite(extent_m) && std::isfinite(step_m))) return 0;
  const double intervals = 2.0 * extent_m / step_m;
  const double whole = std::round(intervals);
  if (!(whole <= kMaxIntervals) || std::abs(intervals - whole) > 1e-6 * std::max(1.0, whole)) return 0;
  return static_cast<int>(whole) + 1;
}

// "<origin>: <key> = <value>: <why>", the form of every study error.
template <typename T>
[[noreturn]] void refuse(const std::string& origin, const std::string& key, const T& value, const std::string& why) {
  std::ostringstream message;
  message << origin << ": " << key << " = " << value << ": " << why;
  throw StudyError(message.str());
}

std::string number_text(double x) {
  std::ostringstream text;
  text << x;
  return text.str();
}

// Reads one study file, keeping the origin (file name) for every message.
class StudyReader {
 public:
  explicit StudyReader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw StudyError(origin_ + ": " + key + ": " + what);
  }
  template <typename T>
  [[noreturn]] void fail_value(const std::string& key, const T& value, const std::string& why) const {
    std::ostringstream message;
    message << key << " = " << value;
    throw StudyError(origin_ + ": " + message.str() + ": " + why);
  }

  void check_keys(const YAML::Node& map, const std::string& prefix,
                  const std::set<std::string>& known) const {
    if (!map.IsMap()) fail(prefix.empty() ? "<top level>" : prefix, "must be a mapping");
    for (const auto& entry : map) {
      // A key that is a list or a mapping (YAML's `? [a, b]`) names nothing.
      if (!entry.first.IsScalar()) {
        fail(prefix.empty() ? "<top level>" : prefix,
             "the key at line " + std::to_string(entry.first.Mark().line + 1) + " is not a name");
      }
      const std::string key = entry.first.Scalar();
      if (!known.contains(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(join(prefix, key), "unknown key (known: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node || !node.IsScalar()) fail(key, "missing or not a number");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail_value(key, node.Scalar(), "not a number");
    }
    if (!std::isfinite(value)) fail_value(key, node.Scalar(), "must be finite");
    return value;
  }
  double number_or(const YAML::Node& node, const std::string& key, double fallback) const {
    return node ? number(node, key) : fallback;
  }
  bool boolean_or(const YAML::Node& node, const std::string& key, bool fallback) const {
    if (!node) return fallback;
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail_value(key, node.IsScalar() ? node.Scalar() : "<non-scalar>", "must be true or false");
    }
  }
  std::string text_or(const YAML::Node& node, const std::string& key, std::string fallback) const {
    if (!node) return fallback;
    if (!node.IsScalar()) fail(key, "must be a string");
    return node.Scalar();
  }

  // A list of angles, or {from, to, step}: from, from + step, ... up to to (inclusive).
  std::vector<double> angles(const YAML::Node& node, const std::string& key) const {
    if (!node) fail(key, "missing");
    std::vector<double> values;
    if (node.IsSequence()) {
      for (std::size_t k = 0; k < node.size(); ++k) {
        values.push_back(number(node[k], key + "[" + std::to_string(k) + "]"));
      }
    } else if (node.IsMap()) {
      check_keys(node, key, {"from", "to", "step"});
      const double from = number(node["from"], key + ".from");
      const double to = number(node["to"], key + ".to");
      const double step = number(node["step"], key + ".step");
      if (!(step > 0.0)) fail_value(key + ".step", step, "must be > 0");
      if (to < from) fail_value(key + ".to", to, "must be >= " + key + ".from");
      const double count = (to - from) / step;
      // Judged before rounding: a count beyond long's range has no meaningful lround().
      if (!(count <= 10000.0)) fail_value(key + ".step", step, "gives more than 10000 values");
      const long steps = std::lround(std::floor(count + 1e-9));
      for (long k = 0; k <= steps; ++k) values.push_back(from + step * static_cast<double>(k));
    } else {
      fail(key, "must be a list of numbers or {from, to, step}");
    }
    if (values.empty()) fail(key, "must give at least one value");
    return values;
  }

  // The grid's keys; validate_study() judges their values and derives nothing the file lacks,
  // so n is laid out here only when the keys make a sane grid (else 0, which validation refuses
  // naming the key at fault).
  PathGrid grid(const YAML::Node& node) const {
    if (!node) fail("grid", "missing");
    check_keys(node, "grid", {"extent_m", "step_m"});
    PathGrid grid;
    grid.extent_m = number(node["extent_m"], "grid.extent_m");
    grid.step_m = number(node["step_m"], "grid.step_m");
    grid.n = grid_size(grid.extent_m, grid.step_m);
    return grid;
  }

 private:
  std::string origin_;
};

solver::OrientationMode parse_mode(const StudyReader& reader, const std::string& text) {
  if (text == "full") return solver::OrientationMode::kFull;
  if (text == "axis") return solver::OrientationMode::kAxis;
  reader.fail_value("orientation_mode", text, "must be full or axis");
}

BranchPolicy parse_policy(const StudyReader& reader, const std::string& text) {
  if (text == "best") return BranchPolicy::kBest;
  if (text == "continuity") return BranchPolicy::kContinuity;
  reader.fail_value("branch_policy", text, "must be best or continuity");
}

}  // namespace

std::string_view to_string(BranchPolicy policy) {
  return policy == BranchPolicy::kBest ? "best" : "continuity";
}

Study parse_study(const std::string& yaml_text, const std::string& origin) {
  const StudyReader reader(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw StudyError(origin + ": malformed YAML: " + e.what());
  }
  reader.check_keys(root, "",
                    {"name", "directions", "grid", "d_th_m", "v_th_mps", "orientation_mode",
                     "collision_checking", "clearance_m", "vehicle_roll_deg", "branch_policy",
                     "acceleration_aware", "reference_link", "root_link", "tip_link"});
  Study study;
  study.name = reader.text_or(root["name"], "name", "");

  const YAML::Node directions = root["directions"];
  if (!directions) reader.fail("directions", "missing");
  reader.check_keys(directions, "directions", {"heading_deg", "pitch_deg"});
  const auto headings = reader.angles(directions["heading_deg"], "directions.heading_deg");
  const auto pitches = reader.angles(directions["pitch_deg"], "directions.pitch_deg");
  // Every direction has at least one path: refuse before laying out more than validate_study()
  // could ever accept.
  if (static_cast<double>(headings.size()) * static_cast<double>(pitches.size()) > kMaxPaths) {
    reader.fail_value("directions", std::to_string(headings.size()) + " headings x " + std::to_string(pitches.size()) +
                                        " pitches", "more than " + std::to_string(static_cast<long>(kMaxPaths)) + " paths in all");
  }
  for (double h : headings) {
    for (double p : pitches) study.directions.push_back({h, p});
  }

  study.grid = reader.grid(root["grid"]);
  study.d_th_m = reader.number(root["d_th_m"], "d_th_m");
  study.v_th_mps = reader.number(root["v_th_mps"], "v_th_mps");
  study.mode = parse_mode(reader, reader.text_or(root["orientation_mode"], "orientation_mode", "full"));
  study.collision_checking = reader.boolean_or(root["collision_checking"], "collision_checking", false);
  study.clearance_m = reader.number_or(root["clearance_m"], "clearance_m", 0.02);
  // The file gives the roll in degrees: judged in its own unit, then held in rad.
  const double roll_deg = reader.number_or(root["vehicle_roll_deg"], "vehicle_roll_deg", 0.0);
  if (std::abs(roll_deg) > 180.0) reader.fail_value("vehicle_roll_deg", roll_deg, "must be within [-180, 180]");
  study.vehicle_roll_rad = roll_deg * kDegree;
  study.branch_policy = parse_policy(reader, reader.text_or(root["branch_policy"], "branch_policy", "best"));
  study.acceleration_aware = reader.boolean_or(root["acceleration_aware"], "acceleration_aware", false);
  study.reference_link = reader.text_or(root["reference_link"], "reference_link", "base_link");
  study.root_link = reader.text_or(root["root_link"], "root_link", "");
  study.tip_link = reader.text_or(root["tip_link"], "tip_link", "");
  validate_study(study, origin);
  return study;
}

void validate_study(const Study& study, const std::string& origin, const std::string& prefix) {
  const auto key = [&prefix](const std::string& name) { return prefix + name; };
  if (study.directions.empty()) throw StudyError(origin + ": " + key("directions") + ": must give at least one direction");
  for (const StudyDirection& d : study.directions) {
    if (!(std::abs(d.heading_deg) <= 360.0)) {
      refuse(origin, key("directions.heading_deg"), d.heading_deg, "must be within [-360, 360]");
    }
    if (!(std::abs(d.pitch_deg) < 90.0)) refuse(origin, key("directions.pitch_deg"), d.pitch_deg, "must be within (-90, 90)");
  }
  const PathGrid& grid = study.grid;
  if (!(grid.extent_m > 0.0) || !std::isfinite(grid.extent_m)) {
    refuse(origin, key("grid.extent_m"), grid.extent_m, "must be finite and > 0");
  }
  if (grid.extent_m > kMaxExtentM) {
    refuse(origin, key("grid.extent_m"), grid.extent_m,
           "must be at most " + number_text(kMaxExtentM) + " m (no docking arm reaches farther)");
  }
  if (!(grid.step_m > 0.0) || !std::isfinite(grid.step_m)) refuse(origin, key("grid.step_m"), grid.step_m, "must be > 0");
  const double intervals = 2.0 * grid.extent_m / grid.step_m;
  const double whole = std::round(intervals);
  if (std::abs(intervals - whole) > 1e-6 * std::max(1.0, whole)) {
    refuse(origin, key("grid.step_m"), grid.step_m, "must divide 2 * grid.extent_m into whole steps");
  }
  if (whole > kMaxIntervals) refuse(origin, key("grid.step_m"), grid.step_m, "gives more than 2001 paths a side");
  if (grid.n != static_cast<int>(whole) + 1) {
    refuse(origin, key("grid.n"), grid.n, "must be 2 extent_m / step_m + 1 = " + std::to_string(static_cast<int>(whole) + 1));
  }
  if (!(study.d_th_m > grid.step_m) || !std::isfinite(study.d_th_m)) {
    refuse(origin, key("d_th_m"), study.d_th_m,
           "must be above grid.step_m = " + number_text(grid.step_m) + " (else no path has a neighbour)");
  }
  if (study.d_th_m > grid.extent_m) {
    refuse(origin, key("d_th_m"), study.d_th_m,
           "must be at most grid.extent_m = " + number_text(grid.extent_m) +
               " (a safety distance wider than the grid's half-width judges no path by its grid)");
  }
  // The analysis' cost: every path solved, and the metric visits every neighbour within d_th of
  // every path. Bounded so that a typo (d_th_m: 1e3 at a 1 mm step) is refused, not run for days.
  const double paths = static_cast<double>(study.directions.size()) * grid.n * grid.n;
  if (paths > kMaxPaths) {
    refuse(origin, key("directions"),
           std::to_string(study.directions.size()) + " directions x " + std::to_string(grid.n) + "^2 paths",
           "more than " + std::to_string(static_cast<long>(kMaxPaths)) + " paths in all");
  }
  const double reach = 2.0 * std::ceil(study.d_th_m / grid.step_m) + 1.0;
  if (paths * reach * reach > kMaxNeighbourVisits) {
    refuse(origin, key("d_th_m"), study.d_th_m,
           "with grid.step_m = " + number_text(grid.step_m) + " and " + std::to_string(static_cast<long>(paths)) +
               " paths the metric would visit " + number_text(paths * reach * reach) + " neighbours, more than " +
               number_text(kMaxNeighbourVisits));
  }
  if (!(study.v_th_mps >= 0.0) || !std::isfinite(study.v_th_mps)) {
    refuse(origin, key("v_th_mps"), study.v_th_mps, "must be finite and >= 0");
  }
  if (!(study.clearance_m >= 0.0) || !std::isfinite(study.clearance_m)) {
    refuse(origin, key("clearance_m"), study.clearance_m, "must be finite and >= 0");
  }
  if (!(std::abs(study.vehicle_roll_rad) <= std::numbers::pi + 1e-12)) {
    refuse(origin, key("vehicle_roll_rad"), study.vehicle_roll_rad, "must be within [-π, π]");
  }
  if (study.reference_link.empty()) throw StudyError(origin + ": " + key("reference_link") + ": must not be empty");
}

Eigen::Vector3d study_reference_point(const Study& study, const solver::KinematicChain& chain) {
  try {
    return chain.X_R_fixed(study.reference_link).translation();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("study reference_link: '" + study.reference_link + "': " + e.what() +
                                "; set reference_link in the study to one of them");
  }
}

double study_extent_bound(const Study& study, const solver::KinematicChain& chain) {
  // Every path farther than R + δ from the reference point (R: the sound reach bound from the
  // first joint's origin, δ: that origin's distance from the reference point) passes the arm
  // out of reach, and the metric counts a neighbour outside the grid as out of reach too: a
  // grid beyond R + δ changes no answer. Twice that leaves room for figures of the arm's
  // surroundings while keeping the run within four times the paths it needs.
  const Eigen::Vector3d p_DR = study_reference_point(study, chain);
  const double delta = (chain.joint(0).X_PJ.translation() - p_DR).norm();
  return 2.0 * (solver::reach_upper_bound(chain) + delta);
}

void check_study_reach(const Study& study, const solver::KinematicChain& chain, const std::string& origin,
                       const std::string& prefix) {
  const double bound = study_extent_bound(study, chain);
  if (!(study.grid.extent_m <= bound)) {
    refuse(origin, prefix + "grid.extent_m", study.grid.extent_m,
           "must be at most " + number_text(bound) + " m, twice what arm " + chain.model_name() +
               " can reach from reference link " + study.reference_link +
               " (sound reach bound plus the reference point's distance from the first joint)");
  }
}

Study load_study(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path) || !in) throw StudyError(path.string() + ": no such file");
  std::ostringstream text;
  text << in.rdbuf();
  Study study = parse_study(text.str(), path.string());
  if (study.name.empty()) study.name = path.stem().string();
  return study;
}

}  // namespace dockplan::planner
