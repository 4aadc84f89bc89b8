#include "dockplan/hardware/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "dockplan/hardware/config_error.hpp"
#include "yaml_fields.hpp"

namespace dockplan::hardware {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

[[noreturn]] void fail_value(const std::string& origin, const std::string& key, double value,
                             const std::string& why) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", value);
  throw ConfigError(origin + ": " + key + " = " + text + ": " + why);
}

void check(const std::string& origin, const std::string& key, double value, bool ok, const std::string& why) {
  if (!ok) fail_value(origin, key, value, why);
}

void validate(const Scenario& s, const std::string& o) {
  const VehiclePath& p = s.path;
  check(o, "duration_s", s.duration_s, s.duration_s > 0.0 && s.duration_s <= 3600.0, "must be in (0, 3600]");
  check(o, "path.heading_deg", p.heading_rad / kDegree, std::abs(p.heading_rad) <= 2.0 * std::numbers::pi,
        "must be in [-360, 360]");
  check(o, "path.pitch_deg", p.pitch_rad / kDegree, std::abs(p.pitch_rad) < 0.5 * std::numbers::pi,
        "must be in (-90, 90)");
  check(o, "path.approach_speed_mps", p.approach_speed_mps, p.approach_speed_mps > 0.0 && p.approach_speed_mps <= 5.0,
        "must be in (0, 5]");
  check(o, "path.lateral_velocity_mps", p.lateral_velocity_mps, std::abs(p.lateral_velocity_mps) <= 5.0,
        "must be in [-5, 5]");
  check(o, "path.drift_start_s", p.drift_start_s, p.drift_start_s >= 0.0 && p.drift_start_s <= 3600.0,
        "must be in [0, 3600]");
  check(o, "path.start_distance_m", p.start_distance_m, p.start_distance_m > 0.0, "must be > 0");
  check(o, "path.sway_amplitude_m", p.sway_amplitude_m, p.sway_amplitude_m >= 0.0, "must be >= 0");
  check(o, "path.sway_period_s", p.sway_period_s, p.sway_period_s > 0.0, "must be > 0");
  const GantryConfig& g = s.gantry;
  static const char* axis[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    check(o, std::string("gantry.upper_m[") + std::to_string(i) + "] (" + axis[i] + ")", g.upper_m[i],
          g.upper_m[i] > g.lower_m[i], "must be above lower_m");
  }
  check(o, "gantry.max_velocity_mps", g.max_velocity_mps, g.max_velocity_mps > 0.0, "must be > 0");
  check(o, "gantry.max_acceleration_mps2", g.max_acceleration_mps2, g.max_acceleration_mps2 > 0.0, "must be > 0");
  const SensorConfig& c = s.sensor;
  check(o, "sensor.rate_hz", c.rate_hz, c.rate_hz > 0.0 && c.rate_hz <= 100.0, "must be in (0, 100]");
  check(o, "sensor.range_noise_m", c.range_noise_m, c.range_noise_m >= 0.0 && c.range_noise_m < 10.0,
        "must be in [0, 10)");
  check(o, "sensor.bearing_noise_deg", c.bearing_noise_rad / kDegree,
        c.bearing_noise_rad >= 0.0 && c.bearing_noise_rad < 10.0 * kDegree, "must be in [0, 10)");
  check(o, "sensor.latency_s", c.latency_s, c.latency_s >= 0.0 && c.latency_s <= 10.0, "must be in [0, 10]");
  check(o, "sensor.dropout_probability", c.dropout_probability,
        c.dropout_probability >= 0.0 && c.dropout_probability < 1.0, "must be in [0, 1)");
  check(o, "sensor.outlier_probability", c.outlier_probability,
        c.outlier_probability >= 0.0 && c.outlier_probability < 1.0, "must be in [0, 1)");
  check(o, "sensor.outlier_offset_m", c.outlier_offset_m, c.outlier_offset_m > 0.0, "must be > 0");
  check(o, "sensor.velocity_noise_mps", c.velocity_noise_mps, c.velocity_noise_mps >= 0.0, "must be >= 0");
  // The mock-up starts where the gantry can put it.
  const Eigen::Vector3d ref = s.reference_point_m.value_or(Eigen::Vector3d::Zero());
  const Eigen::Vector3d start = PathTruth(p, ref, 0.0).position_m;
  for (int i = 0; i < 3; ++i) {
    if (start[i] < g.lower_m[i] || start[i] > g.upper_m[i]) {
      fail_value(o, std::string("path.start (gantry axis ") + axis[i] + ", m)", start[i],
                 "outside the gantry's axis limits: change start_distance_m / start_offset_m or gantry limits");
    }
  }
}

std::array<double, 3> triple(const internal::YamlFields& f, const YAML::Node& node, const std::string& key,
                             std::array<double, 3> fallback) {
  if (!node) return fallback;
  const auto v = f.numbers(node, key, 3);
  return {v[0], v[1], v[2]};
}

void read_path(const internal::YamlFields& f, const YAML::Node& n, VehiclePath* p) {
  if (!n) f.fail("path", "missing (needs at least heading_deg)");
  f.check_keys(n, "path", {"heading_deg", "pitch_deg", "approach_speed_mps", "lateral_velocity_mps",
                           "drift_start_s", "start_offset_m", "start_distance_m", "sway_amplitude_m", "sway_period_s"});
  p->heading_rad = f.number(n["heading_deg"], "path.heading_deg") * kDegree;
  p->pitch_rad = f.number_or(n["pitch_deg"], "path.pitch_deg", 0.0) * kDegree;
  p->approach_speed_mps = f.number_or(n["approach_speed_mps"], "path.approach_speed_mps", p->approach_speed_mps);
  p->lateral_velocity_mps =
      f.number_or(n["lateral_velocity_mps"], "path.lateral_velocity_mps", p->lateral_velocity_mps);
  p->drift_start_s = f.number_or(n["drift_start_s"], "path.drift_start_s", p->drift_start_s);
  if (n["start_offset_m"]) {
    const auto uv = f.numbers(n["start_offset_m"], "path.start_offset_m", 2);
    p->start_offset_m = {uv[0], uv[1]};
  }
  p->start_distance_m = f.number_or(n["start_distance_m"], "path.start_distance_m", p->start_distance_m);
  p->sway_amplitude_m = f.number_or(n["sway_amplitude_m"], "path.sway_amplitude_m", p->sway_amplitude_m);
  p->sway_period_s = f.number_or(n["sway_period_s"], "path.sway_period_s", p->sway_period_s);
}

void read_sensor(const internal::YamlFields& f, const YAML::Node& n, SensorConfig* c) {
  if (!n) return;
  f.check_keys(n, "sensor", {"mode", "rate_hz", "range_noise_m", "bearing_noise_deg", "latency_s",
                             "dropout_probability", "outlier_probability", "outlier_offset_m",
                             "velocity_noise_mps", "position_m"});
  const std::string mode = f.text_or(n["mode"], "sensor.mode", "usbl");
  if (mode == "usbl") {
    c->mode = SensorConfig::Mode::kUsbl;
  } else if (mode == "dvl-ins") {
    c->mode = SensorConfig::Mode::kDvlIns;
    c->rate_hz = 10.0;
  } else {
    f.fail_value("sensor.mode", mode, "must be usbl or dvl-ins");
  }
  c->rate_hz = f.number_or(n["rate_hz"], "sensor.rate_hz", c->rate_hz);
  c->range_noise_m = f.number_or(n["range_noise_m"], "sensor.range_noise_m", c->range_noise_m);
  c->bearing_noise_rad =
      f.number_or(n["bearing_noise_deg"], "sensor.bearing_noise_deg", c->bearing_noise_rad / kDegree) * kDegree;
  c->latency_s = f.number_or(n["latency_s"], "sensor.latency_s", c->latency_s);
  c->dropout_probability = f.number_or(n["dropout_probability"], "sensor.dropout_probability", c->dropout_probability);
  c->outlier_probability = f.number_or(n["outlier_probability"], "sensor.outlier_probability", c->outlier_probability);
  c->outlier_offset_m = f.number_or(n["outlier_offset_m"], "sensor.outlier_offset_m", c->outlier_offset_m);
  c->velocity_noise_mps = f.number_or(n["velocity_noise_mps"], "sensor.velocity_noise_mps", c->velocity_noise_mps);
  if (n["position_m"]) {
    const auto p = f.numbers(n["position_m"], "sensor.position_m", 3);
    c->position_m = {p[0], p[1], p[2]};
  }
}

}  // namespace

const char* to_string(SensorConfig::Mode mode) { return mode == SensorConfig::Mode::kUsbl ? "usbl" : "dvl-ins"; }

PathFrame MakePathFrame(double heading_rad, double pitch_rad) {
  PathFrame f;
  f.d = {std::cos(pitch_rad) * std::cos(heading_rad), std::cos(pitch_rad) * std::sin(heading_rad), std::sin(pitch_rad)};
  f.h = Eigen::Vector3d::UnitZ().cross(f.d).normalized();
  f.w = f.d.cross(f.h);
  Eigen::Matrix3d R;
  R.col(0) = f.d;
  R.col(1) = f.h;
  R.col(2) = f.d.cross(f.h);
  f.body = Eigen::Quaterniond(R);
  return f;
}

VehicleTruth PathTruth(const VehiclePath& p, const Eigen::Vector3d& ref, double t) {
  const PathFrame f = MakePathFrame(p.heading_rad, p.pitch_rad);
  const double omega = 2.0 * std::numbers::pi / p.sway_period_s;
  const double drift_s = std::max(0.0, t - p.drift_start_s);
  const double u = p.start_offset_m.x() + p.lateral_velocity_mps * drift_s + p.sway_amplitude_m * std::sin(omega * t);
  const double du = (t >= p.drift_start_s ? p.lateral_velocity_mps : 0.0) + p.sway_amplitude_m * omega * std::cos(omega * t);
  const double ddu = -p.sway_amplitude_m * omega * omega * std::sin(omega * t);
  const double s = -p.start_distance_m + p.approach_speed_mps * t;
  VehicleTruth truth;
  truth.time_s = t;
  truth.position_m = ref + u * f.h + p.start_offset_m.y() * f.w + s * f.d;
  truth.velocity_mps = du * f.h + p.approach_speed_mps * f.d;
  truth.acceleration_mps2 = ddu * f.h;
  truth.orientation = f.body;
  return truth;
}

void Validate(const Scenario& scenario) { validate(scenario, scenario.file.empty() ? "scenario" : scenario.file.string()); }

Scenario LoadScenario(const std::filesystem::path& file) {
  const YAML::Node root = internal::YamlFields::load_file(file);
  const internal::YamlFields f(file.string());
  f.check_keys(root, "", {"name", "model", "study", "duration_s", "reference_point_m", "arm_start_deg", "seed", "path",
                          "gantry", "sensor"});
  Scenario s;
  s.file = file;
  s.name = f.text_or(root["name"], "name", file.stem().string());
  const auto relative = [&](const char* key) -> std::filesystem::path {
    const std::string text = f.text_or(root[key], key, "");
    if (text.empty()) return {};
    const std::filesystem::path p(text);
    return p.is_absolute() ? p : (file.parent_path() / p).lexically_normal();
  };
  s.model = relative("model");
  s.study = relative("study");
  s.duration_s = f.number_or(root["duration_s"], "duration_s", s.duration_s);
  if (root["reference_point_m"]) {
    const auto r = f.numbers(root["reference_point_m"], "reference_point_m", 3);
    s.reference_point_m = Eigen::Vector3d(r[0], r[1], r[2]);
  }
  if (const YAML::Node arm = root["arm_start_deg"]) {
    if (!arm.IsSequence() || arm.size() == 0) f.fail("arm_start_deg", "must be a list of joint angles, deg");
    for (const double q : f.numbers(arm, "arm_start_deg", arm.size())) s.arm_start_rad.push_back(q * kDegree);
  }
  const double seed = f.number_or(root["seed"], "seed", 1.0);
  if (!(seed >= 0.0 && seed == std::floor(seed) && seed < 9.0e15)) f.fail_value("seed", seed, "must be a whole number >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  read_path(f, root["path"], &s.path);
  if (const YAML::Node g = root["gantry"]) {
    f.check_keys(g, "gantry", {"lower_m", "upper_m", "max_velocity_mps", "max_acceleration_mps2"});
    s.gantry.lower_m = triple(f, g["lower_m"], "gantry.lower_m", s.gantry.lower_m);
    s.gantry.upper_m = triple(f, g["upper_m"], "gantry.upper_m", s.gantry.upper_m);
    s.gantry.max_velocity_mps = f.number_or(g["max_velocity_mps"], "gantry.max_velocity_mps", s.gantry.max_velocity_mps);
    s.gantry.max_acceleration_mps2 =
        f.number_or(g["max_acceleration_mps2"], "gantry.max_acceleration_mps2", s.gantry.max_acceleration_mps2);
  }
  read_sensor(f, root["sensor"], &s.sensor);
  validate(s, file.string());
  return s;
}

}  // namespace dockplan::hardware
