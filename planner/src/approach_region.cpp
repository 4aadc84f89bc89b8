#include "dockplan/planner/approach_region.hpp"

#include <algorithm>
#include <stdexcept>

namespace dockplan::planner {

RegionMap label_regions(std::span<const char> in_set, std::span<const double> offsets_m) {
  const int n = static_cast<int>(offsets_m.size());
  if (in_set.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(n)) {
    throw std::invalid_argument("label_regions: in_set has " + std::to_string(in_set.size()) +
                                " flags, expected n·n = " + std::to_string(n * n));
  }
  RegionMap map;
  map.label.assign(in_set.size(), -1);
  std::vector<int> stack;
  for (int start = 0; start < n * n; ++start) {
    if (!in_set[static_cast<std::size_t>(start)] || map.label[static_cast<std::size_t>(start)] >= 0) continue;
    const int id = static_cast<int>(map.components.size());
    RegionComponent c;
    c.u_min_m = c.v_min_m = 1e300;
    c.u_max_m = c.v_max_m = -1e300;
    double sum_u = 0.0, sum_v = 0.0;
    map.label[static_cast<std::size_t>(start)] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      const int i = k / n, j = k % n;
      const double u = offsets_m[static_cast<std::size_t>(i)], v = offsets_m[static_cast<std::size_t>(j)];
      ++c.path_count;
      sum_u += u, sum_v += v;
      c.u_min_m = std::min(c.u_min_m, u), c.u_max_m = std::max(c.u_max_m, u);
      c.v_min_m = std::min(c.v_min_m, v), c.v_max_m = std::max(c.v_max_m, v);
      const int next[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (const auto& ab : next) {
        if (ab[0] < 0 || ab[1] < 0 || ab[0] >= n || ab[1] >= n) continue;
        const auto a = static_cast<std::size_t>(ab[0] * n + ab[1]);
        if (in_set[a] && map.label[a] < 0) {
          map.label[a] = id;
          stack.push_back(static_cast<int>(a));
        }
      }
    }
    c.centroid_u_m = sum_u / c.path_count;
    c.centroid_v_m = sum_v / c.path_count;
    map.count += c.path_count;
    map.components.push_back(c);
  }
  return map;
}

}  // namespace dockplan::planner
