#include "dockplan/planner/docking/vehicle_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace dockplan::planner::docking {
namespace {

// The first non-finite entry of a 3-vector, named "field.x" etc., or empty.
std::string non_finite(const Eigen::Vector3d& v, const char* field) {
  static const char* const axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(v[k])) return fmt::format("{}.{} = {:g}: must be finite", field, axes[k], v[k]);
  }
  return {};
}

}  // namespace

std::string_view to_string(IntakeCode code) {
  switch (code) {
    case IntakeCode::kAccepted: return "accepted";
    case IntakeCode::kNonFinite: return "non_finite";
    case IntakeCode::kBadQuaternion: return "bad_quaternion";
    case IntakeCode::kStampNotIncreasing: return "stamp_not_increasing";
    case IntakeCode::kTooFast: return "too_fast";
    case IntakeCode::kBadCovariance: return "bad_covariance";
    case IntakeCode::kTooManySources: return "too_many_sources";
  }
  return "unknown";
}

StateIntake::StateIntake(const IntakeOptions& options) : options_(options) {
  const auto positive = [](double value, const char* name) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw std::invalid_argument(fmt::format("{} = {:g}: must be finite and > 0", name, value));
    }
  };
  positive(options.max_speed_mps, "max_speed_mps");
  positive(options.quaternion_tolerance, "quaternion_tolerance");
  positive(options.covariance_symmetry_tolerance, "covariance_symmetry_tolerance");
  if (options.max_sources < 1 || options.max_sources > static_cast<int>(sources_.size())) {
    throw std::invalid_argument(fmt::format("max_sources = {}: must be in [1, {}]", options.max_sources,
                                       static_cast<int>(sources_.size())));
  }
}

IntakeResult StateIntake::reject(IntakeCode code, std::string message) {
  ++rejected_;
  return {code, std::move(message)};
}

int StateIntake::source_slot(const std::string& source) {
  for (int k = 0; k < source_count_; ++k) {
    if (sources_[k].source == source) return k;
  }
  return source_count_ < options_.max_sources ? -1 : -2;
}

void StateIntake::reset_sources() { source_count_ = 0; }

IntakeResult StateIntake::check(VehicleStateSample* s) {
  if (!std::isfinite(s->stamp_s)) {
    return reject(IntakeCode::kNonFinite, fmt::format("stamp_s = {:g}: must be finite", s->stamp_s));
  }
  for (const auto& [v, name] : {std::pair{&s->p_DV, "p_DV"}, std::pair{&s->v_DV_mps, "v_DV_mps"},
                                std::pair{&s->omega_rps, "omega_rps"}}) {
    if (std::string m = non_finite(*v, name); !m.empty()) {
      return reject(IntakeCode::kNonFinite, std::move(m));
    }
  }
  const Eigen::Vector4d q = s->q_DV.coeffs();
  static const char* const q_names[4] = {"x", "y", "z", "w"};
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(q[k])) {
      return reject(IntakeCode::kNonFinite, fmt::format("q_DV.{} = {:g}: must be finite", q_names[k], q[k]));
    }
  }
  for (int k = 0; k < 36; ++k) {
    if (!std::isfinite(s->covariance[k])) {
      return reject(IntakeCode::kNonFinite,
                    fmt::format("covariance[{}] = {:g}: must be finite", k, s->covariance[k]));
    }
  }
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > options_.quaternion_tolerance) {
    return reject(IntakeCode::kBadQuaternion,
                  fmt::format("q_DV norm = {:.9g}: must be 1 within {:g}", norm, options_.quaternion_tolerance));
  }
  for (int r = 0; r < 6; ++r) {
    const double d = s->covariance[r * 6 + r];
    if (d < 0.0) {
      return reject(IntakeCode::kBadCovariance,
                    fmt::format("covariance[{}] = {:g}: diagonal must be >= 0", r * 6 + r, d));
    }
    for (int c = r + 1; c < 6; ++c) {
      const double a = s->covariance[r * 6 + c], b = s->covariance[c * 6 + r];
      if (std::abs(a - b) > options_.covariance_symmetry_tolerance * std::max(1.0, std::abs(a))) {
        return reject(IntakeCode::kBadCovariance,
                      fmt::format("covariance[{}] = {:g} but covariance[{}] = {:g}: must be symmetric",
                             r * 6 + c, a, c * 6 + r, b));
      }
    }
  }
  const double speed = s->v_DV_mps.norm();
  if (speed > options_.max_speed_mps) {
    return reject(IntakeCode::kTooFast, fmt::format("|v_DV_mps| = {:g} m/s: above max_speed_mps = {:g}",
                                               speed, options_.max_speed_mps));
  }
  const int slot = source_slot(s->source);
  if (slot == -2) {
    return reject(IntakeCode::kTooManySources,
                  fmt::format("source = '{:.40}': more than max_sources = {} sources",
                         s->source.c_str(), options_.max_sources));
  }
  if (slot >= 0 && !(s->stamp_s > sources_[slot].stamp_s)) {
    return reject(IntakeCode::kStampNotIncreasing,
                  fmt::format("stamp_s = {:.9g} from source '{:.40}': not after its previous {:.9g}",
                         s->stamp_s, s->source.c_str(), sources_[slot].stamp_s));
  }
  if (slot >= 0) {
    sources_[slot].stamp_s = s->stamp_s;
  } else {
    sources_[source_count_] = {s->source, s->stamp_s};
    ++source_count_;
  }
  s->q_DV.normalize();
  ++accepted_;
  return {};
}

}  // namespace dockplan::planner::docking
