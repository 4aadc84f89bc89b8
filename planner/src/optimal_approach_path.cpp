#include "dockplan/planner/optimal_approach_path.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Min_circle_2.h>
#include <CGAL/Min_circle_2_traits_2.h>
#include <CGAL/Random.h>
#include <CGAL/Simple_cartesian.h>

namespace dockplan::planner {
namespace {

// Exact rational constructions for the MEC: its centre and squared radius of integer grid points
// are rationals, computed without rounding.
using ExactKernel = CGAL::Simple_cartesian<CGAL::Exact_rational>;
using MinCircle = CGAL::Min_circle_2<CGAL::Min_circle_2_traits_2<ExactKernel>>;
// Nearest-neighbour queries need exact predicates only: the sites are integers, which doubles
// hold exactly, so the reported nearest site is the true one.
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Delaunay = CGAL::Delaunay_triangulation_2<Epick>;

struct GridFrame {
  int n;
  double step_m;
  double extent_m;
  double to_metres(double index) const { return -extent_m + step_m * index; }
};

// Every path not in Q, plus the ring of paths just off the grid (any farther off-grid path is
// farther from every point of the grid's box than one of the ring).
Delaunay outside_sites(std::span<const char> in_Q, int n) {
  std::vector<Epick::Point_2> sites;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!in_Q[static_cast<std::size_t>(i * n + j)]) sites.emplace_back(i, j);
    }
  }
  for (int k = -1; k <= n; ++k) {
    sites.emplace_back(-1, k);
    sites.emplace_back(n, k);
    if (k >= 0 && k < n) {
      sites.emplace_back(k, -1);
      sites.emplace_back(k, n);
    }
  }
  return Delaunay(sites.begin(), sites.end());
}

double nearest_outside_squared(const Delaunay& outside, double x, double y) {
  const auto vertex = outside.nearest_vertex(Epick::Point_2(x, y));
  const double dx = vertex->point().x() - x, dy = vertex->point().y() - y;
  return dx * dx + dy * dy;
}

bool on_region_boundary(std::span<const char> in_Q, int n, int i, int j) {
  const int next[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
  for (const auto& ab : next) {
    if (ab[0] < 0 || ab[1] < 0 || ab[0] >= n || ab[1] >= n) return true;
    if (!in_Q[static_cast<std::size_t>(ab[0] * n + ab[1])]) return true;
  }
  return false;
}

OptimalPath minimal_enclosing_circle(std::span<const char> in_Q, const GridFrame& grid,
                                     const Delaunay& outside) {
  // Q's MEC is that of its convex hull, whose vertices lie on Q's boundary: pass only those.
  std::vector<ExactKernel::Point_2> points;
  for (int i = 0; i < grid.n; ++i) {
    for (int j = 0; j < grid.n; ++j) {
      if (in_Q[static_cast<std::size_t>(i * grid.n + j)] && on_region_boundary(in_Q, grid.n, i, j)) {
        points.emplace_back(i, j);
      }
    }
  }
  CGAL::Random random(20240611);  // own generator: the default one is shared state
  const MinCircle circle(points.begin(), points.end(), true, random);
  const double cx = CGAL::to_double(circle.circle().center().x());
  const double cy = CGAL::to_double(circle.circle().center().y());
  const double r2 = CGAL::to_double(circle.circle().squared_radius());
  const double nearest_out2 = nearest_outside_squared(outside, cx, cy);
  // The centre belongs to Q when some path of Q is strictly nearer than every path outside Q;
  // the nearest lattice point is the nearest path of any kind.
  const double lx = std::round(cx) - cx, ly = std::round(cy) - cy;
  const bool in_region = nearest_out2 > lx * lx + ly * ly;
  OptimalPath path;
  path.u_m = grid.to_metres(cx);
  path.v_m = grid.to_metres(cy);
  path.radius_m = std::sqrt(r2) * grid.step_m;
  path.in_region = in_region;
  path.guaranteed_offset_m = in_region ? std::sqrt(nearest_out2) * grid.step_m : 0.0;
  return path;
}

OptimalPath largest_inscribed_circle(std::span<const char> in_Q, const GridFrame& grid,
                                     const Delaunay& outside) {
  const int n = grid.n;
  long best_d2 = -1, best_centre = 0;
  int best_i = 0, best_j = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!in_Q[static_cast<std::size_t>(i * n + j)]) continue;
      // Integer sites and query: the squared distance is an exact small integer.
      const long d2 = std::lround(nearest_outside_squared(outside, i, j));
      const long ci = 2L * i - (n - 1), cj = 2L * j - (n - 1);
      const long centre = ci * ci + cj * cj;
      if (d2 > best_d2 || (d2 == best_d2 && centre < best_centre)) {
        best_d2 = d2, best_centre = centre, best_i = i, best_j = j;
      }
    }
  }
  OptimalPath path;
  path.u_m = grid.to_metres(best_i);
  path.v_m = grid.to_metres(best_j);
  path.radius_m = std::sqrt(static_cast<double>(best_d2)) * grid.step_m;
  path.guaranteed_offset_m = path.radius_m;
  path.in_region = true;
  return path;
}

}  // namespace

OptimalPaths optimal_approach_paths(std::span<const char> in_Q, const PathGrid& grid) {
  if (in_Q.size() != static_cast<std::size_t>(grid.size())) {
    throw std::invalid_argument("optimal_approach_paths: in_Q has " + std::to_string(in_Q.size()) +
                                " flags, expected n·n = " + std::to_string(grid.size()));
  }
  OptimalPaths out;
  bool any = false;
  for (char c : in_Q) any = any || c;
  if (!any) return out;
  const GridFrame frame{grid.n, grid.step_m, grid.extent_m};
  const Delaunay outside = outside_sites(in_Q, grid.n);
  out.mec = minimal_enclosing_circle(in_Q, frame, outside);
  out.inscribed = largest_inscribed_circle(in_Q, frame, outside);
  return out;
}

}  // namespace dockplan::planner
