// dockplan plan: ask a running `dockplan serve` for the plan of one approach direction.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/transport/participant.hpp"
#include "dockplan/transport/plan_service.hpp"

namespace dockplan::apps {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string format_deg(double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%g°", value);
  return buffer;
}

struct PlanArgs {
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
  std::vector<double> offset_m;
  double timeout_s = 5.0;
  std::string nominal = "inscribed";
  bool json = false;
  DdsFlags dds;
};

nlohmann::json path_json(const std::optional<planner::OptimalPath>& path) {
  if (!path) return nullptr;
  return {{"u_m", path->u_m}, {"v_m", path->v_m}, {"radius_m", path->radius_m},
          {"guaranteed_offset_m", path->guaranteed_offset_m}, {"in_region", path->in_region}};
}

nlohmann::json answer_json(const planner::PlanAnswer& a) {
  nlohmann::json out = {{"status", std::string(planner::to_string(a.status))},
                        {"message", a.message},
                        {"heading_deg", a.heading_rad / kDeg},
                        {"pitch_deg", a.pitch_rad / kDeg},
                        {"direction_error_deg", a.direction_error_rad / kDeg},
                        {"solved_on_demand", a.solved_on_demand},
                        {"optimal", {{"mec", path_json(a.mec)}, {"inscribed", path_json(a.inscribed)}}},
                        {"v_th_mps", a.v_th_mps},
                        {"joint_names", a.joint_names},
                        {"model", {{"name", a.model_name}, {"sha256", a.model_sha256}}},
                        {"study", a.study_name}};
  out["nominal_pose"] = nullptr;
  if (a.nominal) {
    const Eigen::Vector3d p = a.nominal->X_DT.translation();
    const Eigen::Quaterniond o(a.nominal->X_DT.linear());
    out["nominal_pose"] = {{"u_m", a.nominal->u_m}, {"v_m", a.nominal->v_m}, {"q", a.nominal->q},
                           {"s_m", a.nominal->s_m},
                           {"tcp_position_m", {p.x(), p.y(), p.z()}},
                           {"tcp_quaternion_xyzw", {o.x(), o.y(), o.z(), o.w()}}};
  }
  out["at_offset"] = nullptr;
  if (a.at_offset) {
    out["at_offset"] = {{"grid_u_m", a.at_offset->u_m}, {"grid_v_m", a.at_offset->v_m},
                        {"on_grid", a.at_offset->on_grid}, {"metric_mps", a.at_offset->metric_mps},
                        {"in_guaranteed_region", a.at_offset->in_guaranteed_region}};
  }
  return out;
}

void print_path(const char* name, const std::optional<planner::OptimalPath>& path) {
  if (!path) {
    std::printf("  %-10s none (empty guaranteed region)\n", name);
    return;
  }
  std::printf("  %-10s u %+.3f m  v %+.3f m  radius %.3f m  guaranteed offset %.3f m\n", name,
              path->u_m, path->v_m, path->radius_m, path->guaranteed_offset_m);
}

void print_text(const planner::PlanAnswer& a) {
  std::printf("plan: %s%s%s\n", std::string(planner::to_string(a.status)).c_str(),
              a.message.empty() ? "" : ": ", a.message.c_str());
  if (a.status == planner::PlanStatus::kBadRequest || a.status == planner::PlanStatus::kOutsideStudy ||
      a.status == planner::PlanStatus::kInternalError || a.status == planner::PlanStatus::kBusy) {
    return;
  }
  std::printf("direction: heading %.2f deg, pitch %.2f deg (%.2f deg from the request%s)\n",
              a.heading_rad / kDeg, a.pitch_rad / kDeg, a.direction_error_rad / kDeg,
              a.solved_on_demand ? ", solved on demand" : ", analysed");
  std::printf("optimal approach path (v_th %.3f m/s):\n", a.v_th_mps);
  print_path("inscribed", a.inscribed);
  print_path("mec", a.mec);
  if (a.nominal) {
    std::printf("nominal docking pose at path (%+.3f, %+.3f) m, s %.3f m:\n  q [rad]", a.nominal->u_m,
                a.nominal->v_m, a.nominal->s_m);
    for (std::size_t k = 0; k < a.nominal->q.size(); ++k) {
      std::printf(" %s %.4f", k < a.joint_names.size() ? a.joint_names[k].c_str() : "?", a.nominal->q[k]);
    }
    const Eigen::Vector3d p = a.nominal->X_DT.translation();
    std::printf("\n  TCP (%.4f, %.4f, %.4f) m in the DS frame\n", p.x(), p.y(), p.z());
  }
  if (a.at_offset) {
    std::printf("at the current offset: path (%+.3f, %+.3f) m%s, m = %.3f m/s, %s\n", a.at_offset->u_m,
                a.at_offset->v_m, a.at_offset->on_grid ? "" : " (off the analysed grid)",
                a.at_offset->metric_mps,
                a.at_offset->in_guaranteed_region ? "in the guaranteed region" : "NOT in the guaranteed region");
  }
  std::printf("provenance: model %s (sha256 %.12s), study %s\n", a.model_name.c_str(),
              a.model_sha256.c_str(), a.study_name.c_str());
}

int plan(const PlanArgs& args) {
  if (!(args.timeout_s > 0.0) || !std::isfinite(args.timeout_s)) {
    throw std::invalid_argument("--timeout = " + std::to_string(args.timeout_s) + ": must be > 0 s");
  }
  if (!args.offset_m.empty() && args.offset_m.size() != 2) {
    throw std::invalid_argument("--offset takes 2 values (U V, m), got " + std::to_string(args.offset_m.size()));
  }
  if (args.nominal != "inscribed" && args.nominal != "mec") {
    throw std::invalid_argument("--nominal = '" + args.nominal + "': must be inscribed or mec");
  }
  // The request's own checks speak radians; the flags are in degrees, so check them here first.
  if (!std::isfinite(args.heading_deg) || std::abs(args.heading_deg) > 360.0) {
    throw std::invalid_argument("--heading = " + format_deg(args.heading_deg) + ", outside [-360°, 360°]");
  }
  if (!std::isfinite(args.pitch_deg) || !(std::abs(args.pitch_deg) < 90.0)) {
    throw std::invalid_argument("--pitch = " + format_deg(args.pitch_deg) +
                                ", outside (-90°, 90°): a path must not be vertical");
  }
  for (std::size_t k = 0; k < args.offset_m.size(); ++k) {
    if (!std::isfinite(args.offset_m[k])) {
      throw std::invalid_argument("--offset[" + std::to_string(k + 1) + "] (" + (k == 0 ? "u" : "v") +
                                  ") = " + std::to_string(args.offset_m[k]) + ": must be finite, m");
    }
  }
  planner::PlanQuery query;
  query.heading_rad = args.heading_deg * kDeg;
  query.pitch_rad = args.pitch_deg * kDeg;
  if (args.offset_m.size() == 2) query.offset_m = Eigen::Vector2d(args.offset_m[0], args.offset_m[1]);
  query.nominal = args.nominal == "mec" ? planner::NominalPath::kMec : planner::NominalPath::kInscribed;
  const std::string invalid = planner::PlanLookup::validate(query);
  if (!invalid.empty()) throw std::invalid_argument(invalid);

  transport::Participant participant(args.dds.options("operator"), "dockplan plan");
  transport::PlanClient client(participant);
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(args.timeout_s));
  const transport::PlanResult result = client.plan(query, timeout);
  if (result.call == transport::CallStatus::kTimeout) {
    std::fprintf(stderr,
                 "dockplan plan: the plan service took the request but did not answer within %.1f s "
                 "on %s. A direction outside the study is analysed on demand, which can take longer "
                 "(the service logs how long); ask again, or with a longer --timeout.\n",
                 args.timeout_s, args.dds.describe().c_str());
    return kExitUsage;
  }
  if (result.call != transport::CallStatus::kOk) {
    std::fprintf(stderr,
                 "dockplan plan: no plan service answered within %.1f s on %s (%s). Is `dockplan "
                 "serve` running with the same --domain and --transport/--dds-profile?\n",
                 args.timeout_s, args.dds.describe().c_str(), transport::to_string(result.call));
    return kExitUsage;
  }
  if (args.json) {
    std::cout << answer_json(result.answer).dump(2) << "\n";
  } else {
    print_text(result.answer);
  }
  switch (result.answer.status) {
    case planner::PlanStatus::kOk: return kExitOk;
    case planner::PlanStatus::kNoGuaranteedRegion: return kExitNoRegion;
    default: return kExitNo;
  }
}

}  // namespace

Command add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* sub = app.add_subcommand("plan", "Ask a running `dockplan serve` for a docking plan");
  sub->add_option("--heading", args->heading_deg, "approach heading, deg (180: straight at the arm)")
      ->required();
  sub->add_option("--pitch", args->pitch_deg, "approach pitch, deg (> 0 ascends)")->capture_default_str();
  sub->add_option("--offset", args->offset_m, "the vehicle's current offset U V, m")->expected(2);
  sub->add_option("--timeout", args->timeout_s, "how long to wait for a service and its reply, s")
      ->capture_default_str();
  sub->add_option("--nominal", args->nominal, "nominal docking pose for: inscribed or mec")
      ->capture_default_str();
  sub->add_flag("--json", args->json, "print JSON");
  add_dds_flags(sub, &args->dds);
  return {sub, [args]() { return plan(*args); }};
}

}  // namespace dockplan::apps
