#include "dockplan/hardware/simulated_arm.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dockplan/hardware/config_error.hpp"
#include "yaml_fields.hpp"

namespace dockplan::hardware {

double PidGains::natural_frequency_rad_s() const { return std::sqrt(kp_per_s2); }
double PidGains::damping_ratio() const { return kd_per_s / (2.0 * std::sqrt(kp_per_s2)); }

namespace {

PidGains read_gains(const internal::YamlFields& f, const YAML::Node& node, const std::string& key) {
  f.check_keys(node, key, {"kp_per_s2", "ki_per_s3", "kd_per_s", "integral_limit_rad_s",
                           "velocity_feedforward"});
  PidGains g;
  g.kp_per_s2 = f.number(node["kp_per_s2"], key + ".kp_per_s2");
  g.ki_per_s3 = f.number_or(node["ki_per_s3"], key + ".ki_per_s3", 0.0);
  g.kd_per_s = f.number(node["kd_per_s"], key + ".kd_per_s");
  g.integral_limit_rad_s = f.number_or(node["integral_limit_rad_s"], key + ".integral_limit_rad_s", 0.0);
  g.velocity_feedforward = f.boolean_or(node["velocity_feedforward"], key + ".velocity_feedforward", false);
  return g;
}

void fail_value(const std::string& origin, const std::string& key, double value, const std::string& why) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", value);
  throw ConfigError(origin + ": " + key + " = " + text + ": " + why);
}

void validate(const SimulatedArmConfig& c, const std::string& origin) {
  const std::string p = c.preset.empty() ? "gains" : "presets." + c.preset;
  if (!(c.gains.kp_per_s2 > 0.0)) fail_value(origin, p + ".kp_per_s2", c.gains.kp_per_s2, "must be > 0");
  if (!(c.gains.ki_per_s3 >= 0.0)) fail_value(origin, p + ".ki_per_s3", c.gains.ki_per_s3, "must be >= 0");
  if (!(c.gains.kd_per_s >= 0.0)) fail_value(origin, p + ".kd_per_s", c.gains.kd_per_s, "must be >= 0");
  if (!(c.gains.integral_limit_rad_s >= 0.0)) {
    fail_value(origin, p + ".integral_limit_rad_s", c.gains.integral_limit_rad_s, "must be >= 0");
  }
  if (!(c.step_s > 0.0 && c.step_s <= 0.001)) {
    fail_value(origin, "actuator.step_s", c.step_s, "must be in (0, 0.001] (at least 1 kHz)");
  }
  if (!(c.transport_delay_s >= 0.0 && c.transport_delay_s <= 1.0)) {
    fail_value(origin, "actuator.transport_delay_s", c.transport_delay_s, "must be in [0, 1]");
  }
  if (!(c.encoder_resolution_rad >= 0.0 && c.encoder_resolution_rad < 0.1)) {
    fail_value(origin, "actuator.encoder_resolution_rad", c.encoder_resolution_rad, "must be in [0, 0.1)");
  }
  if (!(c.encoder_noise_rad >= 0.0 && c.encoder_noise_rad < 0.1)) {
    fail_value(origin, "actuator.encoder_noise_rad", c.encoder_noise_rad, "must be in [0, 0.1)");
  }
  if (!(c.actuator_limit_scale >= 1.0 && c.actuator_limit_scale <= 10.0)) {
    fail_value(origin, "actuator.actuator_limit_scale", c.actuator_limit_scale, "must be in [1, 10]");
  }
}

}  // namespace

void Validate(const SimulatedArmConfig& config) { validate(config, "simulated arm"); }

SimulatedArmConfig LoadSimulatedArmConfig(const std::filesystem::path& file, const std::string& preset) {
  const YAML::Node root = internal::YamlFields::load_file(file);
  const internal::YamlFields f(file.string());
  f.check_keys(root, "", {"preset", "presets", "actuator"});
  SimulatedArmConfig c;
  c.preset = preset.empty() ? f.text_or(root["preset"], "preset", "") : preset;
  const YAML::Node presets = root["presets"];
  if (!presets || !presets.IsMap()) f.fail("presets", "missing or not a mapping of preset names to gains");
  if (c.preset.empty()) f.fail("preset", "missing: name one of the presets");
  if (!presets[c.preset]) {
    std::string known;
    for (const auto& entry : presets) known += (known.empty() ? "" : ", ") + entry.first.as<std::string>();
    f.fail_value("preset", c.preset, "unknown preset (known: " + known + ")");
  }
  for (const auto& entry : presets) {  // every preset is checked, not just the one in use
    const std::string name = entry.first.as<std::string>();
    const PidGains gains = read_gains(f, entry.second, "presets." + name);
    if (name == c.preset) c.gains = gains;
  }
  if (const YAML::Node a = root["actuator"]) {
    f.check_keys(a, "actuator", {"step_s", "transport_delay_s", "encoder_resolution_rad",
                                 "encoder_noise_rad", "actuator_limit_scale", "seed"});
    c.step_s = f.number_or(a["step_s"], "actuator.step_s", c.step_s);
    c.transport_delay_s = f.number_or(a["transport_delay_s"], "actuator.transport_delay_s", c.transport_delay_s);
    c.encoder_resolution_rad =
        f.number_or(a["encoder_resolution_rad"], "actuator.encoder_resolution_rad", c.encoder_resolution_rad);
    c.encoder_noise_rad = f.number_or(a["encoder_noise_rad"], "actuator.encoder_noise_rad", c.encoder_noise_rad);
    c.actuator_limit_scale =
        f.number_or(a["actuator_limit_scale"], "actuator.actuator_limit_scale", c.actuator_limit_scale);
    const double seed = f.number_or(a["seed"], "actuator.seed", 1.0);
    if (!(seed >= 0.0 && seed == std::floor(seed) && seed < 9.0e15)) {
      f.fail_value("actuator.seed", seed, "must be a whole number >= 0");
    }
    c.seed = static_cast<std::uint64_t>(seed);
  }
  validate(c, file.string());
  return c;
}

SimulatedArm::SimulatedArm(std::vector<AxisSpec> axes, SimulatedArmConfig config,
                           std::vector<double> initial_position)
    : AxisDevice(std::move(axes)), config_(std::move(config)), initial_position_(std::move(initial_position)) {
  validate(config_, "simulated arm");
  if (initial_position_.empty()) {
    for (const auto& a : this->axes()) initial_position_.push_back(std::clamp(0.0, a.lower, a.upper));
  }
  if (static_cast<int>(initial_position_.size()) != size()) {
    throw std::invalid_argument("SimulatedArm: initial_position has " + std::to_string(initial_position_.size()) +
                                " values for " + std::to_string(size()) + " joints");
  }
  for (int i = 0; i < size(); ++i) {
    const AxisSpec& a = this->axes()[static_cast<std::size_t>(i)];
    const double q = initial_position_[static_cast<std::size_t>(i)];
    if (!(q >= a.lower && q <= a.upper)) {
      throw std::invalid_argument("SimulatedArm: initial_position of '" + a.name + "' = " + std::to_string(q) +
                                  ": outside its limits");
    }
  }
}

void SimulatedArm::set_log(std::ostream* log) {
  log_ = log;
  if (log_ == nullptr) return;
  *log_ << "t_s";
  for (const auto& a : axes()) *log_ << ',' << a.name << "_ref," << a.name << "_q," << a.name << "_v," << a.name << "_a";
  *log_ << '\n';
}

Result SimulatedArm::on_configure() {
  const std::size_t n = axes().size();
  q_ = initial_position_;
  v_.assign(n, 0.0);
  a_.assign(n, 0.0);
  integral_.assign(n, 0.0);
  steps_ = 0;
  rng_.seed(config_.seed);
  noise_.reset();
  hold_here();
  for (std::size_t i = 0; i < n; ++i) {
    position_state_[i] = measure(i);
    velocity_state_[i] = v_[i];
  }
  return Result::Ok();
}

void SimulatedArm::hold_here() {
  ref_q_ = q_;
  ref_v_.assign(q_.size(), 0.0);
  pending_.clear();
}

Result SimulatedArm::on_deactivate() {
  hold_here();
  return Result::Ok();
}

double SimulatedArm::measure(std::size_t joint) {
  double q = q_[joint];
  if (config_.encoder_noise_rad > 0.0) q += config_.encoder_noise_rad * noise_(rng_);
  if (config_.encoder_resolution_rad > 0.0) {
    q = std::round(q / config_.encoder_resolution_rad) * config_.encoder_resolution_rad;
  }
  return q;
}

Result SimulatedArm::on_write(double time_s, double) {
  if (!pending_.empty() && time_s < pending_.back().apply_s - config_.transport_delay_s) {
    return Result::Fail(ResultCode::kError, "write(): time " + std::to_string(time_s) +
                                                " s is before the previous write's");
  }
  pending_.push_back({time_s + config_.transport_delay_s, position_command_, velocity_command_});
  return Result::Ok();
}

Result SimulatedArm::on_read(double time_s, double) {
  const double dt = config_.step_s;
  if (time_s < sim_time_s() - 1e-9) {
    return Result::Fail(ResultCode::kError, "read(): time " + std::to_string(time_s) +
                                                " s is before the simulated time " + std::to_string(sim_time_s()) + " s");
  }
  // Steps are counted, not summed, so the clock never drifts from k·dt.
  while (static_cast<double>(steps_ + 1) * dt <= time_s + 1e-9) step();
  for (std::size_t i = 0; i < q_.size(); ++i) {
    position_state_[i] = measure(i);
    velocity_state_[i] = v_[i];
  }
  return Result::Ok();
}

void SimulatedArm::step() {
  const double dt = config_.step_s;
  const double now = sim_time_s();
  while (!pending_.empty() && pending_.front().apply_s <= now + 1e-9) {
    ref_q_ = pending_.front().position;
    ref_v_ = pending_.front().velocity;
    pending_.pop_front();
  }
  const PidGains& g = config_.gains;
  bool saturated = false;
  bool stopped = false;
  for (std::size_t i = 0; i < q_.size(); ++i) {
    const AxisSpec& axis = axes()[i];
    const double a_max = axis.max_acceleration * config_.actuator_limit_scale;
    const double v_max = axis.max_velocity * config_.actuator_limit_scale;
    const double e = ref_q_[i] - measure(i);
    const double v_ff = g.velocity_feedforward ? ref_v_[i] : 0.0;
    const double u = g.kp_per_s2 * e + g.ki_per_s3 * integral_[i] + g.kd_per_s * (v_ff - v_[i]);
    double a = std::clamp(u, -a_max, a_max);
    // Anti-windup: integrate only while the actuator follows the loop, or when the error drives
    // the output back out of saturation; and never beyond the bound.
    if (g.ki_per_s3 > 0.0 && (a == u || e * u < 0.0)) {
      integral_[i] = std::clamp(integral_[i] + e * dt, -g.integral_limit_rad_s, g.integral_limit_rad_s);
    }
    const double v_next = std::clamp(v_[i] + a * dt, -v_max, v_max);
    if (a != u || v_next != v_[i] + a * dt) saturated = true;
    a = (v_next - v_[i]) / dt;
    q_[i] += v_[i] * dt + 0.5 * a * dt * dt;
    v_[i] = v_next;
    a_[i] = a;
    if (q_[i] < axis.lower || q_[i] > axis.upper) {
      q_[i] = std::clamp(q_[i], axis.lower, axis.upper);
      v_[i] = 0.0;
      stopped = true;
    }
  }
  ++steps_;
  if (saturated) ++saturated_steps_;
  if (stopped) ++stop_steps_;
  if (log_ != nullptr) {
    char cell[128];
    std::snprintf(cell, sizeof cell, "%.6f", sim_time_s());
    *log_ << cell;
    for (std::size_t i = 0; i < q_.size(); ++i) {
      std::snprintf(cell, sizeof cell, ",%.9g,%.9g,%.9g,%.9g", ref_q_[i], q_[i], v_[i], a_[i]);
      *log_ << cell;
    }
    *log_ << '\n';
  }
}

}  // namespace dockplan::hardware
