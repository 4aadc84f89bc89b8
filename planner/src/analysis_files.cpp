#include "dockplan/planner/analysis_files.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include "atomic_file.hpp"

namespace dockplan::planner {
namespace {

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  std::string buffer = fmt::format("{:.{}f}", value, decimals);
  return buffer;
}

std::string optimal_cells(const std::optional<OptimalPath>& o) {
  std::string buffer;
  if (!o) {
    buffer = fmt::format("{:<16} {:>7} {:>8}", "-", "-", "-");
  } else {
    std::string centre = fmt::format("({:.3f},{:.3f})", o->u_m, o->v_m);
    buffer = fmt::format("{:<16} {:7.3f} {:8.3f}", centre, o->radius_m, o->guaranteed_offset_m);
  }
  return buffer;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  internal::write_file_atomically(path, [&text](std::ostream& out) { out << text; });
}

}  // namespace

std::string summary_text(const Analysis& analysis) {
  const Study& s = analysis.study;
  std::ostringstream out;
  out << "dockplan analysis: model " << analysis.model_name << " (URDF sha256 " << analysis.model_sha256.substr(0, 12)
      << "), study " << s.name << "\n";
  out << "grid " << s.grid.n << " x " << s.grid.n << " paths per direction, offsets -" << s.grid.extent_m << " .. +"
      << s.grid.extent_m << " m, step " << s.grid.step_m << " m; d_th " << s.d_th_m << " m, v_th " << s.v_th_mps
      << " m/s\n";
  out << "orientation " << (s.mode == solver::OrientationMode::kFull ? "full" : "axis") << ", collision checking "
      << (s.collision_checking ? "on (clearance " + fixed(s.clearance_m, 3) + " m)" : std::string("off"))
      << ", branch policy " << to_string(s.branch_policy) << ", t_AP "
      << (s.acceleration_aware ? "rest-to-rest under acceleration limits" : "velocity limits only") << "\n\n";
  std::string line = fmt::format("{:>7} {:>6} {:>8} {:>6} {:>6} {:>7} | {:<16} {:>7} {:>8} | {:<16} {:>7} {:>8} | {:>8}\n", "heading",
                "pitch", "feasible", "poses", "Q", "max m", "MEC centre", "r", "offset", "inscribed centre", "r",
                "offset", "spearman");
  out << line;
  line = fmt::format("{:>7} {:>6} {:>8} {:>6} {:>6} {:>7} | {:<16} {:>7} {:>8} | {:<16} {:>7} {:>8} | {:>8}\n", "deg", "deg",
                "paths", "", "paths", "m/s", "(u,v) m", "m", "m", "(u,v) m", "m", "m", "manip~m");
  out << line;
  for (const auto& d : analysis.directions) {
    double top = 0.0;
    for (double m : d.metric_mps) {
      if (std::isfinite(m)) top = std::max(top, m);
    }
    line = fmt::format("{:7g} {:6g} {:8} {:6} {:6} {:7.3f} | {} | {} | {:>8}\n", d.direction.heading_deg,
                  d.direction.pitch_deg, d.feasible.count, d.poses.size(), d.guaranteed.count, top,
                  optimal_cells(d.mec).c_str(), optimal_cells(d.inscribed).c_str(),
                  fixed(d.manipulability_spearman, 3).c_str());
    out << line;
  }
  out << "\nfeasible: paths with a docking pose; Q: guaranteed region m >= v_th; offset: guaranteed offset, the\n"
         "distance from the centre to the nearest path not in Q (0 when the centre is not in Q); MEC: the\n"
         "paper's minimal enclosing circle of Q; inscribed: the largest circle inside Q; spearman: rank\n"
         "correlation of the nominal pose's manipulability with m over feasible paths.\n";
  return out.str();
}

std::string direction_figure_name(const StudyDirection& direction) {
  std::string buffer = fmt::format("direction_{:g}_{:g}.svg", direction.heading_deg, direction.pitch_deg);
  return buffer;
}

std::vector<std::string> write_analysis_files(const Analysis& analysis, const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error(dir.string() + ": cannot create directory: " + error.message());
  std::vector<std::string> names;
  {
    internal::write_file_atomically(dir / "analysis.json",
                                    [&analysis](std::ostream& out) { write_analysis_json(analysis, out); });
    names.push_back("analysis.json");
  }
  write_file(dir / "summary.txt", summary_text(analysis));
  names.push_back("summary.txt");
  write_file(dir / "dockability.svg", dockability_svg(analysis));
  names.push_back("dockability.svg");
  for (std::size_t d = 0; d < analysis.directions.size(); ++d) {
    const std::string name = direction_figure_name(analysis.directions[d].direction);
    write_file(dir / name, direction_svg(analysis, d));
    names.push_back(name);
  }
  return names;
}

}  // namespace dockplan::planner
