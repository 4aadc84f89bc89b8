// Plan lookup: nearest analysed direction, its optimal paths, nominal pose, metric at an offset.

#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace dockplan::planner {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;


std::string describe(const char* field, double value, const char* rule) {
  std::string buffer = fmt::format("{} = {:.9g}: {}", field, value, rule);
  return buffer;
}

// Nearest grid coordinate index to x and whether x lies within half a step of it.
std::pair<int, bool> nearest_index(const std::vector<double>& offsets_m, double step_m, double x) {
  const int n = static_cast<int>(offsets_m.size());
  const double k = std::round((x - offsets_m.front()) / step_m);
  const int index = static_cast<int>(std::clamp(k, 0.0, static_cast<double>(n - 1)));
  return {index, std::abs(x - offsets_m[index]) <= 0.5 * step_m * (1.0 + 1e-9)};
}

// The flat index of the path to take the nominal pose from: the grid path nearest (u, v) if it is
// in Q and has a pose, else the nearest path that is (a non-convex Q's MEC centre can lie outside).
int nominal_path_index(const DirectionAnalysis& direction, double step_m, double u_m, double v_m) {
  const int n = static_cast<int>(direction.offsets_m.size());
  const int i = nearest_index(direction.offsets_m, step_m, u_m).first;
  const int j = nearest_index(direction.offsets_m, step_m, v_m).first;
  const auto usable = [&](int k) {
    return direction.guaranteed.label[k] >= 0 && direction.best_pose[k] >= 0;
  };
  if (usable(i * n + j)) return i * n + j;
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n * n; ++k) {
    if (!usable(k)) continue;
    const double du = direction.offsets_m[k / n] - u_m;
    const double dv = direction.offsets_m[k % n] - v_m;
    const double distance = du * du + dv * dv;
    if (distance < best_distance) best_distance = distance, best = k;
  }
  return best;
}

}  // namespace

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kBadRequest: return "bad request";
    case PlanStatus::kOutsideStudy: return "outside study";
    case PlanStatus::kNoGuaranteedRegion: return "no guaranteed region";
    case PlanStatus::kInternalError: return "internal error";
    case PlanStatus::kBusy: return "busy";
  }
  return "unknown";
}

PlanLookup::PlanLookup(const Analysis& analysis, const solver::KinematicChain& chain,
                       const PlanLookupOptions& options)
    : analysis_(analysis), chain_(chain), options_(options) {
  if (static_cast<int>(analysis.joint_names.size()) != chain.dof()) {
    throw std::invalid_argument("analysis joint_names has " +
                                std::to_string(analysis.joint_names.size()) +
                                " joints but the chain has " + std::to_string(chain.dof()));
  }
  if (!(options.max_direction_error_rad >= 0.0) ||
      !(options.max_direction_error_rad <= std::numbers::pi)) {
    throw std::invalid_argument(describe("max_direction_error_rad", options.max_direction_error_rad,
                                         "must be in [0, pi]"));
  }
  for (const DirectionAnalysis& direction : analysis.directions) {
    directions_d_.push_back(solver::travel_direction(direction.direction.heading_deg * kDegToRad,
                                             direction.direction.pitch_deg * kDegToRad));
  }
}

std::string PlanLookup::validate(const PlanQuery& query) {
  if (!std::isfinite(query.heading_rad) || std::abs(query.heading_rad) > 2.0 * std::numbers::pi) {
    return describe("heading_rad", query.heading_rad, "must be finite and within [-2 pi, 2 pi]");
  }
  if (!std::isfinite(query.pitch_rad) || std::abs(query.pitch_rad) >= 0.5 * std::numbers::pi) {
    return describe("pitch_rad", query.pitch_rad, "must be finite and within (-pi/2, pi/2)");
  }
  if (query.offset_m && !std::isfinite(query.offset_m->x())) {
    return describe("offset_m[0] (u)", query.offset_m->x(), "must be finite");
  }
  if (query.offset_m && !std::isfinite(query.offset_m->y())) {
    return describe("offset_m[1] (v)", query.offset_m->y(), "must be finite");
  }
  return {};
}

std::pair<int, double> PlanLookup::nearest_direction(const Eigen::Vector3d& d) const {
  int best = -1;
  double best_angle = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < directions_d_.size(); ++k) {
    const double angle = solver::angle_between(directions_d_[k], d);
    if (angle < best_angle) best_angle = angle, best = static_cast<int>(k);
  }
  return {best, best_angle};
}

std::pair<int, double> PlanLookup::nearest(double heading_rad, double pitch_rad) const {
  return nearest_direction(solver::travel_direction(heading_rad, pitch_rad));
}

PlanAnswer PlanLookup::answer(const PlanQuery& query) const {
  PlanAnswer answer;
  answer.v_th_mps = analysis_.study.v_th_mps;
  answer.model_name = analysis_.model_name;
  answer.model_sha256 = analysis_.model_sha256;
  answer.study_name = analysis_.study.name;
  answer.joint_names = analysis_.joint_names;
  answer.message = validate(query);
  if (!answer.message.empty()) {
    answer.status = PlanStatus::kBadRequest;
    return answer;
  }
  const auto [index, angle] = nearest_direction(solver::travel_direction(query.heading_rad, query.pitch_rad));
  if (index < 0 || angle > options_.max_direction_error_rad) {
    answer.status = PlanStatus::kOutsideStudy;
    answer.message = index < 0 ? "the analysis has no directions"
                               : describe("direction error (rad)", angle,
                                          "the nearest analysed direction is farther than "
                                          "max_direction_error_rad");
    return answer;
  }
  const DirectionAnalysis& direction = analysis_.directions[index];
  answer.heading_rad = direction.direction.heading_deg * kDegToRad;
  answer.pitch_rad = direction.direction.pitch_deg * kDegToRad;
  answer.direction_error_rad = angle;
  fill_paths(direction, query, &answer);
  return answer;
}

void PlanLookup::fill_paths(const DirectionAnalysis& direction, const PlanQuery& query,
                            PlanAnswer* answer) const {
  const double step_m = analysis_.study.grid.step_m;
  const int n = static_cast<int>(direction.offsets_m.size());
  if (query.offset_m) {
    const auto [i, u_on] = nearest_index(direction.offsets_m, step_m, query.offset_m->x());
    const auto [j, v_on] = nearest_index(direction.offsets_m, step_m, query.offset_m->y());
    OffsetAssessment at{.u_m = direction.offsets_m[i], .v_m = direction.offsets_m[j],
                        .on_grid = u_on && v_on, .metric_mps = 0.0, .in_guaranteed_region = false};
    if (at.on_grid) {
      at.metric_mps = direction.metric_mps[i * n + j];
      at.in_guaranteed_region = direction.guaranteed.label[i * n + j] >= 0;
    }
    answer->at_offset = at;
  }
  answer->mec = direction.mec;
  answer->inscribed = direction.inscribed;
  const std::optional<OptimalPath>& chosen =
      query.nominal == NominalPath::kMec ? direction.mec : direction.inscribed;
  const int k = chosen ? nominal_path_index(direction, step_m, chosen->u_m, chosen->v_m) : -1;
  if (k < 0) {
    answer->status = PlanStatus::kNoGuaranteedRegion;
    answer->message = describe("v_th_mps", analysis_.study.v_th_mps,
                               "no analysed path of this direction reaches it");
    return;
  }
  const AnalyzedPose& pose = direction.poses[direction.best_pose[k]];
  NominalDockingPose nominal;
  nominal.u_m = direction.offsets_m[k / n];
  nominal.v_m = direction.offsets_m[k % n];
  nominal.q.assign(pose.q.data(), pose.q.data() + pose.q.size());
  nominal.s_m = pose.s_m;
  nominal.X_DT = chain_.X_RT(pose.q);
  answer->nominal = std::move(nominal);
  answer->status = PlanStatus::kOk;
}

}  // namespace dockplan::planner
