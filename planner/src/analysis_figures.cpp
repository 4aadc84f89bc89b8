// SVG figures of an analysis, written by hand (no plotting dependency). Cells of equal colour in
// a row are merged into one rectangle so the reference study's 385,875 paths stay a few MB.

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "dockplan/planner/analysis_files.hpp"
#include "xml_text.hpp"

namespace dockplan::planner {
namespace {

constexpr int kLevels = 24;  // colour steps of the red → green scale
constexpr const char* kNoPose = "#c8c8c8";

using internal::xml_text;

// Red (0) → yellow → green (1), as the paper's Fig. 4.
std::string scale_colour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = t < 0.5 ? 1.0 : 2.0 * (1.0 - t);
  const double g = t < 0.5 ? 2.0 * t : 1.0;
  std::string buffer = fmt::format("#{:02x}{:02x}{:02x}", static_cast<int>(std::lround(215 * r + 20)),
                static_cast<int>(std::lround(175 * g + 30)), 40);
  return buffer;
}

double metric_scale(const Analysis& analysis) {
  double top = analysis.study.v_th_mps;
  for (const auto& d : analysis.directions) {
    for (double m : d.metric_mps) {
      if (std::isfinite(m)) top = std::max(top, m);
    }
  }
  return top > 0.0 ? top : 1.0;
}

// Colour level of path k: -1 no pose, else 0..kLevels-1.
int level(const DirectionAnalysis& d, std::size_t k, double top) {
  if (d.pose_count[k] == 0) return -1;
  const double m = std::isfinite(d.metric_mps[k]) ? d.metric_mps[k] : top;
  return std::min(kLevels - 1, static_cast<int>(m / top * kLevels));
}

// A panel of side `size` px at (x0, y0): u to the right, v up; cell (i, j) spans one step.
struct Panel {
  double x0, y0, size;
  int n;
  double cell() const { return size / n; }
  double x(double i) const { return x0 + i * cell(); }             // left edge of column i
  double y(double j) const { return y0 + size - j * cell(); }      // bottom edge of row j
};

void draw_map(std::ostringstream& svg, const DirectionAnalysis& d, const Panel& p, double top) {
  const int n = p.n;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n;) {
      const int lv = level(d, static_cast<std::size_t>(i * n + j), top);
      int end = i + 1;
      while (end < n && level(d, static_cast<std::size_t>(end * n + j), top) == lv) ++end;
      const std::string colour = lv < 0 ? kNoPose : scale_colour((lv + 0.5) / kLevels);
      svg << "<rect x=\"" << fmt::format("{:.2f}", p.x(i)) << "\" y=\"" << fmt::format("{:.2f}", p.y(j + 1)) << "\" width=\""
          << fmt::format("{:.2f}", (end - i) * p.cell() + 0.4) << "\" height=\"" << fmt::format("{:.2f}", p.cell() + 0.4)
          << "\" fill=\"" << colour << "\"/>\n";
      i = end;
    }
  }
}

// The outline of the guaranteed region: every cell edge between a path in Q and one not in Q.
void draw_contour(std::ostringstream& svg, const DirectionAnalysis& d, const Panel& p, double width) {
  const int n = p.n;
  auto in_Q = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < n && j < n && d.guaranteed.label[static_cast<std::size_t>(i * n + j)] >= 0;
  };
  svg << "<path fill=\"none\" stroke=\"#000\" stroke-width=\"" << width << "\" d=\"";
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!in_Q(i, j)) continue;
      if (!in_Q(i - 1, j)) svg << "M" << fmt::format("{:.2f}", p.x(i)) << " " << fmt::format("{:.2f}", p.y(j)) << "V" << fmt::format("{:.2f}", p.y(j + 1));
      if (!in_Q(i + 1, j)) svg << "M" << fmt::format("{:.2f}", p.x(i + 1)) << " " << fmt::format("{:.2f}", p.y(j)) << "V" << fmt::format("{:.2f}", p.y(j + 1));
      if (!in_Q(i, j - 1)) svg << "M" << fmt::format("{:.2f}", p.x(i)) << " " << fmt::format("{:.2f}", p.y(j)) << "H" << fmt::format("{:.2f}", p.x(i + 1));
      if (!in_Q(i, j + 1)) svg << "M" << fmt::format("{:.2f}", p.x(i)) << " " << fmt::format("{:.2f}", p.y(j + 1)) << "H" << fmt::format("{:.2f}", p.x(i + 1));
    }
  }
  svg << "\"/>\n";
}

void draw_legend(std::ostringstream& svg, double x, double y, double width, double top, double v_th) {
  const double h = 14.0;
  for (int k = 0; k < kLevels; ++k) {
    svg << "<rect x=\"" << fmt::format("{:.2f}", x + width * k / kLevels) << "\" y=\"" << y << "\" width=\""
        << fmt::format("{:.2f}", width / kLevels + 0.3) << "\" height=\"" << h << "\" fill=\""
        << scale_colour((k + 0.5) / kLevels) << "\"/>\n";
  }
  svg << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << width << "\" height=\"" << h
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double xt = x + width * std::min(1.0, v_th / top);
  svg << "<line x1=\"" << fmt::format("{:.2f}", xt) << "\" y1=\"" << y - 3 << "\" x2=\"" << fmt::format("{:.2f}", xt) << "\" y2=\""
      << y + h + 3 << "\" stroke=\"#000\" stroke-width=\"2\"/>\n";
  svg << "<text x=\"" << x - 6 << "\" y=\"" << y + h - 2 << "\" text-anchor=\"end\">m(P)</text>\n";
  svg << "<text x=\"" << x << "\" y=\"" << y + h + 14 << "\">0 m/s</text>\n";
  svg << "<text x=\"" << x + width << "\" y=\"" << y + h + 14 << "\" text-anchor=\"end\">"
      << fmt::format("{:.3g}", top) << " m/s</text>\n";
  svg << "<text x=\"" << fmt::format("{:.2f}", xt) << "\" y=\"" << y - 6 << "\" text-anchor=\"middle\">v_th "
      << fmt::format("{:.3g}", v_th) << " m/s</text>\n";
  svg << "<rect x=\"" << x + width + 80 << "\" y=\"" << y << "\" width=\"" << h << "\" height=\"" << h
      << "\" fill=\"" << kNoPose << "\" stroke=\"#333\"/>\n";
  svg << "<text x=\"" << x + width + 80 + h + 5 << "\" y=\"" << y + h - 2 << "\">no docking pose</text>\n";
  svg << "<text x=\"" << x + width + 220 << "\" y=\"" << y + h - 2
      << "\">black outline: guaranteed region m &#8805; v_th</text>\n";
}

std::string header(double width, double height) {
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"sans-serif\" font-size=\"12\" shape-rendering=\"crispEdges\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
  return svg.str();
}

std::vector<double> unique_sorted(const Analysis& analysis, bool heading) {
  std::set<double> values;
  for (const auto& d : analysis.study.directions) values.insert(heading ? d.heading_deg : d.pitch_deg);
  return {values.begin(), values.end()};
}

// Ticks and labels in metres along a panel's bottom (u) and left (v) edges at -extent, 0, extent.
void draw_panel_axes(std::ostringstream& svg, const Panel& p, const PathGrid& grid) {
  for (const double t : {-grid.extent_m, 0.0, grid.extent_m}) {
    const double idx = (t + grid.extent_m) / grid.step_m + 0.5;
    const std::string label = fmt::format("{:g}", t);
    svg << "<path d=\"M" << fmt::format("{:.2f}", p.x(idx)) << " " << fmt::format("{:.2f}", p.y0 + p.size) << "v4M"
        << fmt::format("{:.2f}", p.x0) << " " << fmt::format("{:.2f}", p.y(idx)) << "h-4\" stroke=\"#333\"/>\n";
    svg << "<text x=\"" << fmt::format("{:.2f}", p.x(idx)) << "\" y=\"" << fmt::format("{:.2f}", p.y0 + p.size + 14)
        << "\" font-size=\"10\" text-anchor=\"middle\">" << label << "</text>\n";
    svg << "<text x=\"" << fmt::format("{:.2f}", p.x0 - 6) << "\" y=\"" << fmt::format("{:.2f}", p.y(idx) + 3.5)
        << "\" font-size=\"10\" text-anchor=\"end\">" << label << "</text>\n";
  }
}

void draw_circle(std::ostringstream& svg, const Panel& p, const Analysis& a, const OptimalPath& o,
                 const char* colour, const char* dash) {
  const auto& grid = a.study.grid;
  // Offsets to panel coordinates: index = (offset + extent) / step, cell centres at index + 0.5.
  const double ci = (o.u_m + grid.extent_m) / grid.step_m + 0.5;
  const double cj = (o.v_m + grid.extent_m) / grid.step_m + 0.5;
  const double r = o.radius_m / grid.step_m * p.cell();
  svg << "<circle cx=\"" << fmt::format("{:.2f}", p.x(ci)) << "\" cy=\"" << fmt::format("{:.2f}", p.y(cj)) << "\" r=\""
      << fmt::format("{:.2f}", r) << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" shape-rendering=\"geometricPrecision\"" << dash << "/>\n";
  svg << "<circle cx=\"" << fmt::format("{:.2f}", p.x(ci)) << "\" cy=\"" << fmt::format("{:.2f}", p.y(cj))
      << "\" r=\"5\" fill=\"" << colour << "\" stroke=\"#fff\"/>\n";
}

}  // namespace

std::string dockability_svg(const Analysis& analysis) {
  const auto headings = unique_sorted(analysis, true);
  const auto pitches = unique_sorted(analysis, false);
  const int columns = static_cast<int>(headings.size()), rows = static_cast<int>(pitches.size());
  // Gaps leave room for each panel's tick labels (left and below).
  const double panel = 160.0, gap_x = 40.0, gap_y = 34.0, left = 110.0, topm = 76.0;
  const double width = left + columns * (panel + gap_x) + 20.0;
  const double height = topm + rows * (panel + gap_y) + 80.0;
  const double top = metric_scale(analysis);
  std::ostringstream svg;
  svg << header(std::max(width, 840.0), height);
  svg << "<text x=\"20\" y=\"22\" font-size=\"15\">Dockability m(P): " << xml_text(analysis.model_name)
      << ", study " << xml_text(analysis.study.name) << "</text>\n";
  svg << "<text x=\"20\" y=\"40\">A panel per approach direction (heading across, pitch up); in each, the "
         "path offsets u (m) to the right and v (m) up</text>\n";
  for (int c = 0; c < columns; ++c) {
    svg << "<text x=\"" << left + c * (panel + gap_x) + panel / 2 << "\" y=\"" << topm - 8
        << "\" text-anchor=\"middle\">heading " << fmt::format("{:g}", headings[static_cast<std::size_t>(c)]) << "&#176;</text>\n";
  }
  // Highest pitch on top.
  auto row_y = [&](int r) { return topm + (rows - 1 - r) * (panel + gap_y); };
  for (int r = 0; r < rows; ++r) {
    svg << "<text x=\"" << left - 34 << "\" y=\"" << row_y(r) + panel / 2 << "\" text-anchor=\"end\">pitch "
        << fmt::format("{:g}", pitches[static_cast<std::size_t>(r)]) << "&#176;</text>\n";
  }
  for (const auto& d : analysis.directions) {
    const int c = static_cast<int>(std::find(headings.begin(), headings.end(), d.direction.heading_deg) - headings.begin());
    const int r = static_cast<int>(std::find(pitches.begin(), pitches.end(), d.direction.pitch_deg) - pitches.begin());
    const Panel p{left + c * (panel + gap_x), row_y(r), panel, analysis.study.grid.n};
    draw_map(svg, d, p, top);
    draw_contour(svg, d, p, 1.2);
    svg << "<rect x=\"" << p.x0 << "\" y=\"" << p.y0 << "\" width=\"" << panel << "\" height=\"" << panel
        << "\" fill=\"none\" stroke=\"#333\"/>\n";
    draw_panel_axes(svg, p, analysis.study.grid);
  }
  draw_legend(svg, 60.0, height - 40.0, 240.0, top, analysis.study.v_th_mps);
  svg << "</svg>\n";
  return svg.str();
}

std::string direction_svg(const Analysis& analysis, std::size_t index) {
  const DirectionAnalysis& d = analysis.directions.at(index);
  const auto& grid = analysis.study.grid;
  const double size = 560.0, left = 70.0, topm = 50.0;
  const double top = metric_scale(analysis);
  std::ostringstream svg;
  svg << header(left + size + 260.0, topm + size + 150.0);
  svg << "<text x=\"" << left << "\" y=\"24\" font-size=\"15\">" << xml_text(analysis.model_name) << ", heading "
      << fmt::format("{:g}", d.direction.heading_deg) << "&#176;, pitch " << fmt::format("{:g}", d.direction.pitch_deg)
      << "&#176;: guaranteed region (m &#8805; " << fmt::format("{:g}", analysis.study.v_th_mps)
      << " m/s) and optimal approach paths</text>\n";
  const Panel p{left, topm, size, grid.n};
  draw_map(svg, d, p, top);
  draw_contour(svg, d, p, 2.5);
  svg << "<rect x=\"" << left << "\" y=\"" << topm << "\" width=\"" << size << "\" height=\"" << size
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  // Axis ticks every 0.5 m (or the extent when smaller).
  const double tick = grid.extent_m >= 1.0 ? 0.5 : grid.extent_m / 2.0;
  for (double t = -std::floor(grid.extent_m / tick) * tick; t <= grid.extent_m + 1e-9; t += tick) {
    const double idx = (t + grid.extent_m) / grid.step_m + 0.5;
    svg << "<text x=\"" << fmt::format("{:.1f}", p.x(idx)) << "\" y=\"" << topm + size + 16
        << "\" text-anchor=\"middle\">" << fmt::format("{:g}", t) << "</text>\n";
    svg << "<text x=\"" << left - 6 << "\" y=\"" << fmt::format("{:.1f}", p.y(idx) + 4) << "\" text-anchor=\"end\">"
        << fmt::format("{:g}", t) << "</text>\n";
  }
  svg << "<text x=\"" << left + size / 2 << "\" y=\"" << topm + size + 32
      << "\" text-anchor=\"middle\">u (m, along h: vehicle's left)</text>\n";
  svg << "<text x=\"18\" y=\"" << topm + size / 2 << "\" transform=\"rotate(-90 18 " << topm + size / 2
      << ")\" text-anchor=\"middle\">v (m, along w)</text>\n";
  // Central approach path.
  const double c0 = grid.extent_m / grid.step_m + 0.5;
  svg << "<path d=\"M" << fmt::format("{:.2f}", p.x(c0) - 6) << " " << fmt::format("{:.2f}", p.y(c0)) << "h12M" << fmt::format("{:.2f}", p.x(c0))
      << " " << fmt::format("{:.2f}", p.y(c0) - 6) << "v12\" stroke=\"#000\" stroke-width=\"1.5\"/>\n";
  double y = topm + size + 56;
  if (d.mec) draw_circle(svg, p, analysis, *d.mec, "#1f4fd1", " stroke-dasharray=\"8 5\"");
  if (d.inscribed) draw_circle(svg, p, analysis, *d.inscribed, "#b0179a", "");
  auto line = [&](const std::string& text, const char* colour) {
    svg << "<text x=\"" << left << "\" y=\"" << y << "\" fill=\"" << colour << "\">" << text << "</text>\n";
    y += 17;
  };
  if (d.mec) {
    line("dashed: minimal enclosing circle of Q (paper), centre (" + fmt::format("{:.3f}", d.mec->u_m) + ", " +
             fmt::format("{:.3f}", d.mec->v_m) + ") m, r " + fmt::format("{:.3f}", d.mec->radius_m) + " m, guaranteed offset " +
             fmt::format("{:.3f}", d.mec->guaranteed_offset_m) + " m",
         "#1f4fd1");
  }
  if (d.inscribed) {
    line("solid: largest circle inside Q, centre (" + fmt::format("{:.3f}", d.inscribed->u_m) + ", " +
             fmt::format("{:.3f}", d.inscribed->v_m) + ") m, guaranteed offset " +
             fmt::format("{:.3f}", d.inscribed->guaranteed_offset_m) + " m",
         "#b0179a");
  }
  if (!d.mec) line("the guaranteed region is empty: no optimal approach path", "#000");
  line("+ central approach path (0, 0); black outline: guaranteed region; grey: no docking pose", "#000");
  draw_legend(svg, left, y + 12, 220.0, top, analysis.study.v_th_mps);
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace dockplan::planner
