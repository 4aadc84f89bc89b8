// analysis.json: written by hand for the large per-path arrays (a reference study holds millions
// of numbers; building a DOM of them would double the peak memory) and with nlohmann::json for
// the small objects.

#include <charconv>
#include <cmath>
#include <ostream>

#include <nlohmann/json.hpp>

#include "dockplan/planner/analysis_files.hpp"

namespace dockplan::planner {
namespace {

// Shortest round-trip text of a number; null for NaN and infinities, which JSON lacks.
class NumberWriter {
 public:
  explicit NumberWriter(std::ostream& out) : out_(out) {}
  void number(double value) {
    if (!std::isfinite(value)) {
      out_ << "null";
      return;
    }
    const auto result = std::to_chars(buffer_, buffer_ + sizeof buffer_, value);
    out_.write(buffer_, result.ptr - buffer_);
  }
  void integer(long value) {
    const auto result = std::to_chars(buffer_, buffer_ + sizeof buffer_, value);
    out_.write(buffer_, result.ptr - buffer_);
  }
  template <typename Range>
  void numbers(const Range& values) {
    out_ << '[';
    bool first = true;
    for (const auto& v : values) {
      if (!first) out_ << ',';
      first = false;
      if constexpr (std::is_integral_v<std::decay_t<decltype(v)>>) {
        integer(v);
      } else {
        number(v);
      }
    }
    out_ << ']';
  }

 private:
  std::ostream& out_;
  char buffer_[32];
};

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json optimal_json(const std::optional<OptimalPath>& path) {
  if (!path) return nullptr;
  return {{"u_m", path->u_m},
          {"v_m", path->v_m},
          {"radius_m", path->radius_m},
          {"guaranteed_offset_m", path->guaranteed_offset_m},
          {"in_region", path->in_region}};
}

void write_region(const RegionMap& region, NumberWriter& numbers, std::ostream& out) {
  nlohmann::json components = nlohmann::json::array();
  for (const auto& c : region.components) {
    components.push_back({{"path_count", c.path_count},
                          {"u_min_m", c.u_min_m},
                          {"u_max_m", c.u_max_m},
                          {"v_min_m", c.v_min_m},
                          {"v_max_m", c.v_max_m},
                          {"centroid_u_m", c.centroid_u_m},
                          {"centroid_v_m", c.centroid_v_m}});
  }
  out << "{\"count\":" << region.count << ",\"components\":" << components.dump() << ",\"labels\":";
  numbers.numbers(region.label);
  out << '}';
}

void write_direction(const DirectionAnalysis& d, std::ostream& out) {
  NumberWriter numbers(out);
  out << "{\"heading_deg\":";
  numbers.number(d.direction.heading_deg);
  out << ",\"pitch_deg\":";
  numbers.number(d.direction.pitch_deg);
  out << ",\n\"offsets_m\":";
  numbers.numbers(d.offsets_m);
  out << ",\n\"pose_count\":";
  numbers.numbers(d.pose_count);
  out << ",\n\"metric_mps\":";
  numbers.numbers(d.metric_mps);
  out << ",\n\"poses\":[";
  for (std::size_t p = 0; p < d.poses.size(); ++p) {
    const AnalyzedPose& pose = d.poses[p];
    out << (p ? ",[" : "[");
    numbers.integer(pose.i);
    out << ',';
    numbers.integer(pose.j);
    out << ',';
    numbers.number(pose.s_m);
    for (int k = 0; k < pose.q.size(); ++k) {
      out << ',';
      numbers.number(pose.q[k]);
    }
    out << ']';
  }
  out << "],\n\"pose_clearance_m\":[";
  for (std::size_t p = 0; p < d.poses.size(); ++p) {
    if (p) out << ',';
    numbers.number(d.poses[p].clearance_m);
  }
  out << "],\n\"pose_manipulability\":[";
  for (std::size_t p = 0; p < d.poses.size(); ++p) {
    if (p) out << ',';
    numbers.number(d.poses[p].manipulability);
  }
  out << "],\n\"nominal_pose\":";
  numbers.numbers(d.best_pose);
  out << ",\n\"feasible_region\":";
  write_region(d.feasible, numbers, out);
  out << ",\n\"guaranteed_region\":";
  write_region(d.guaranteed, numbers, out);
  const nlohmann::json optimal = {{"mec", optimal_json(d.mec)}, {"inscribed", optimal_json(d.inscribed)}};
  out << ",\n\"optimal\":" << optimal.dump() << ",\n\"manipulability_spearman\":"
      << number_or_null(d.manipulability_spearman).dump() << "}";
}

}  // namespace

nlohmann::json study_to_json(const Study& study) {
  nlohmann::json directions = nlohmann::json::array();
  constexpr double kDegree = 3.14159265358979323846 / 180.0;
  for (const auto& d : study.directions) {
    directions.push_back({{"heading_rad", d.heading_deg * kDegree}, {"pitch_rad", d.pitch_deg * kDegree}});
  }
  return {{"name", study.name},
          {"directions", directions},
          {"grid", {{"extent_m", study.grid.extent_m}, {"step_m", study.grid.step_m}, {"n", study.grid.n}}},
          {"d_th_m", study.d_th_m},
          {"v_th_mps", study.v_th_mps},
          {"orientation_mode", study.mode == solver::OrientationMode::kFull ? "full" : "axis"},
          {"collision_checking", study.collision_checking},
          {"clearance_m", study.clearance_m},
          {"vehicle_roll_rad", study.vehicle_roll_rad},
          {"branch_policy", std::string(to_string(study.branch_policy))},
          {"acceleration_aware", study.acceleration_aware},
          {"reference_link", study.reference_link},
          {"root_link", study.root_link},
          {"tip_link", study.tip_link}};
}

nlohmann::json pose_search_to_json(const PoseSearch& search) {
  return {{"seed_spacing_m", search.seed_spacing_m},
          {"multistart_seeds", search.multistart_seeds},
          {"max_sweeps", search.max_sweeps}};
}

void write_analysis_json(const Analysis& analysis, std::ostream& out) {
  const nlohmann::json model = {{"name", analysis.model_name},
                                {"sha256", analysis.model_sha256},
                                {"limits_sha256", analysis.limits_sha256},
                                {"joint_names", analysis.joint_names}};
  out << "{\"format\":\"" << kAnalysisFormat << "\",\n\"model\":" << model.dump()
      << ",\n\"study\":" << study_to_json(analysis.study).dump()
      << ",\n\"pose_search\":" << pose_search_to_json(analysis.search).dump() << ",\n\"directions\":[\n";
  for (std::size_t d = 0; d < analysis.directions.size(); ++d) {
    if (d) out << ",\n";
    write_direction(analysis.directions[d], out);
  }
  out << "\n]}\n";
}

}  // namespace dockplan::planner
