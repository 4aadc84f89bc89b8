#include "dockplan/planner/docking/docking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "dockplan/planner/dockability_analysis.hpp"
#include "dockplan/solver/motion/synchronized_profile.hpp"

namespace dockplan::planner::docking {

namespace {

constexpr int kPendingCapacity = 64;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Formats into a fixed buffer (no allocation on the control thread): a text longer than the
// buffer is cut at its end, and always terminated.
template <std::size_t N, typename... Args>
void format_into(std::array<char, N>& buffer, fmt::format_string<Args...> pattern, Args&&... args) {
  static_assert(N > 0);
  *fmt::format_to_n(buffer.data(), N - 1, pattern, std::forward<Args>(args)...).out = '\0';
}

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) throw std::invalid_argument(fmt::format("ControllerOptions::{} = {:g}: {}", field, value, rule));
}

void validate(const ControllerOptions& o) {
  const auto positive = [](double v, const char* f) {
    require(std::isfinite(v) && v > 0.0, f, v, "must be finite and > 0");
  };
  const auto non_negative = [](double v, const char* f) {
    require(std::isfinite(v) && v >= 0.0, f, v, "must be finite and >= 0");
  };
  positive(o.rate_hz, "rate_hz");
  non_negative(o.state_timeout_s, "state_timeout_s");
  require(std::isfinite(o.state_timeout_periods) && o.state_timeout_periods >= 1.0,
          "state_timeout_periods", o.state_timeout_periods, "must be finite and >= 1");
  positive(o.state_timeout_min_s, "state_timeout_min_s");
  require(std::isfinite(o.state_timeout_max_s) && o.state_timeout_max_s >= o.state_timeout_min_s,
          "state_timeout_max_s", o.state_timeout_max_s, "must be finite and >= state_timeout_min_s");
  positive(o.joint_state_timeout_s, "joint_state_timeout_s");
  positive(o.max_speed_mps, "max_speed_mps");
  positive(o.capture_range_m, "capture_range_m");
  positive(o.capture_tolerance_m, "capture_tolerance_m");
  non_negative(o.capture_dwell_s, "capture_dwell_s");
  non_negative(o.grasp_time_s, "grasp_time_s");
  non_negative(o.tracking_error_bound_m, "tracking_error_bound_m");
  non_negative(o.tracking_error_grace_s, "tracking_error_grace_s");
  require(std::isfinite(o.lateral_speed_margin) && o.lateral_speed_margin >= 0.0 &&
              o.lateral_speed_margin < 1.0,
          "lateral_speed_margin", o.lateral_speed_margin, "must be in [0, 1)");
  positive(o.max_capture_time_s, "max_capture_time_s");
  non_negative(o.lateral_speed_sigmas, "lateral_speed_sigmas");
  non_negative(o.max_drift_std_m, "max_drift_std_m");
  require(std::isfinite(o.innovation_blend_s), "innovation_blend_s", o.innovation_blend_s,
          "must be finite");
  positive(o.replan_agreement_m, "replan_agreement_m");
  positive(o.replan_max_age_s, "replan_max_age_s");
  non_negative(o.replan_interval_s, "replan_interval_s");
  require(o.ik_failure_ticks >= 1, "ik_failure_ticks", o.ik_failure_ticks, "must be >= 1");
  require(std::isfinite(o.target_velocity_smoothing) && o.target_velocity_smoothing > 0.0 &&
              o.target_velocity_smoothing <= 1.0,
          "target_velocity_smoothing", o.target_velocity_smoothing, "must be in (0, 1]");
  positive(o.max_direction_error_rad, "max_direction_error_rad");
  non_negative(o.prediction_filter_s, "prediction_filter_s");
  require(o.prediction == PredictionModel::kVelocity || o.prediction == PredictionModel::kPositionOnly,
          "prediction", static_cast<double>(o.prediction), "must be kVelocity or kPositionOnly");
}

// The analysis with the metric that holds on the real arm (see DockingController).
Analysis acceleration_aware(const Analysis& analysis, const solver::KinematicChain& chain) {
  if (static_cast<int>(analysis.joint_names.size()) != chain.dof()) {
    throw std::invalid_argument(fmt::format("analysis has {} joints, the chain {}",
                                       static_cast<int>(analysis.joint_names.size()), chain.dof()));
  }
  Analysis out = analysis;
  if (out.study.acceleration_aware) return out;
  out.study.acceleration_aware = true;
  for (DirectionAnalysis& direction : out.directions) evaluate_direction(out.study, chain, &direction);
  return out;
}

PlanLookupOptions lookup_options(const ControllerOptions& o) {
  PlanLookupOptions l;
  l.max_direction_error_rad = o.max_direction_error_rad;
  return l;
}

solver::DockingPoseOptions pose_options(const Study& study) {
  solver::DockingPoseOptions p;
  p.mode = study.mode;
  p.roll_rad = study.vehicle_roll_rad;
  p.clearance_m = study.clearance_m;
  p.report_clearance = false;  // the fast yes/no check only: the tick has microseconds
  p.seeds = 0;
  p.max_iterations = 20;
  return p;
}

bool finite_joints(const solver::JointVector& v, int n) { return v.size() == n && v.allFinite(); }

}  // namespace

struct DockingController::RunSetup {
  std::uint64_t run = 0;  // the command epoch of its START
  std::optional<solver::ApproachDirection> direction;
  int direction_index = -1;
  solver::JointVector q_nominal;
  double s_nominal_m = 0.0;
};

struct DockingController::ReplanRequest {
  std::uint64_t id = 0;
  std::uint64_t epoch = 0;  // phase_entries_ when requested
  double t0_s = 0.0;        // the tick's now: the plan's t = 0
  solver::JointVector q0, v0;
  solver::VehicleMotion vehicle;
  double horizon_s = 0.0;
};

struct DockingController::Replan {
  std::uint64_t id = 0;
  std::uint64_t epoch = 0;
  double t0_s = 0.0;
  bool ok = false;
  std::string message;
  solver::JointTrajectory trajectory;
  double T_s = 0.0;
  Eigen::Vector3d p_dock_m = Eigen::Vector3d::Zero();
  double solve_ms = 0.0;
};

struct DockingController::PendingSample {
  VehicleStateSample sample;
  double receive_time_s = 0.0;
  int source_slot = -1;  // in rates_
};

struct DockingController::Preparation {
  std::uint64_t run = 0;  // the START it belongs to
  bool ok = false;
  std::string message;
  solver::JointTrajectory trajectory;
};

DockingController::DockingController(const solver::KinematicChain& chain, const Analysis& analysis,
                                     const solver::ClearanceModel* clearance,
                                     const ControllerOptions& options)
    : chain_(chain),
      clearance_(clearance),
      options_((validate(options), options)),
      analysis_(acceleration_aware(analysis, chain)),
      lookup_(analysis_, chain, lookup_options(options)),
      poses_(chain, clearance, pose_options(analysis_.study)),
      limits_(solver::MotionLimits::FromChain(chain)),
      step_(limits_, 1.0 / options.rate_hz),
      joint_names_(analysis_.joint_names),
      p_DR_(chain.X_R_fixed(analysis_.study.reference_link).translation()),
      dt_nominal_(1.0 / options.rate_hz),
      tracking_bound_m_(options.tracking_error_bound_m > 0.0 ? options.tracking_error_bound_m
                                                              : analysis_.study.d_th_m),
      intake_([&] {
        IntakeOptions i;
        i.max_speed_mps = options.max_speed_mps;
        return i;
      }()),
      pending_(new PendingSample[kPendingCapacity]),
      setup_(std::make_unique<RunSetup>()),
      run_(std::make_unique<RunSetup>()),
      estimator_(options.estimator),
      drained_(new PendingSample[kPendingCapacity]) {
  const int n = chain.dof();
  for (int k = 0; k < kPendingCapacity; ++k) {
    pending_[k].sample.source.reserve(64);
    drained_[k].sample.source.reserve(64);
  }
  cmd_q_ = cmd_qd_ = cmd_qdd_ = solver::JointVector::Zero(n);
  target_q_ = target_qd_ = analysed_seed_ = solver::JointVector::Zero(n);
  velocity_limits_ = chain.velocity_limits();
  shared_commanded_q_ = solver::JointVector::Zero(n);
  reason_ = "not started";
  preparation_ = std::make_unique<Preparation>();
  replan_request_ = std::make_unique<ReplanRequest>();
  replan_request_->q0 = replan_request_->v0 = solver::JointVector::Zero(n);
  replan_ = std::make_unique<Replan>();
  // Last: the worker reads the members above.
  if (options_.replan) replan_thread_ = std::thread(&DockingController::replan_worker, this);
}

bool DockingController::replan_solving() const {
  return replan_busy_.load(std::memory_order_acquire);
}

bool DockingController::preparation_solving() const {
  return worker_busy_.load(std::memory_order_acquire);
}

DockingController::~DockingController() {
  {
    const std::lock_guard lock(replan_request_mutex_);
    replan_stop_ = true;
  }
  replan_cv_.notify_one();
  if (replan_thread_.joinable()) replan_thread_.join();
  const std::lock_guard worker_lock(worker_mutex_);
  if (worker_.joinable()) worker_.join();
}

// ---- listener side ----------------------------------------------------------------------------

IntakeResult DockingController::offer_vehicle_state(const VehicleStateSample& sample,
                                                    double receive_time_s) {
  VehicleStateSample checked = sample;
  IntakeResult result;
  {
    const std::lock_guard lock(intake_mutex_);
    result = intake_.check(&checked);
    if (!result.accepted()) {
      last_rejection_ = result.message;
      return result;
    }
  }
  const std::lock_guard lock(handoff_mutex_);
  if (pending_count_ == kPendingCapacity) {
    // The tick is not draining: keep the newest, drop the oldest.
    std::move(pending_.get() + 1, pending_.get() + kPendingCapacity, pending_.get());
    --pending_count_;
    ++pending_dropped_;
  }
  // The source's rate: the running mean of its stamp differences (weight 0.2: a few fixes).
  int slot = -1;
  for (int k = 0; k < rate_count_; ++k) {
    if (std::strncmp(rates_[k].name.data(), checked.source.c_str(), rates_[k].name.size() - 1) ==
        0) {
      slot = k;
    }
  }
  if (slot < 0 && rate_count_ < kMaxRateSources) {
    slot = rate_count_++;
    format_into(rates_[slot].name, "{}", checked.source);
  }
  if (slot >= 0) {
    SourceRate& r = rates_[slot];
    const double latency = std::isfinite(receive_time_s) ? std::max(0.0, receive_time_s - checked.stamp_s) : 0.0;
    if (r.count >= 1) {
      const double period = checked.stamp_s - r.last_stamp_s;
      r.period_s = r.count == 1 ? period : r.period_s + 0.2 * (period - r.period_s);
    }
    r.latency_s = r.count == 0 ? latency : r.latency_s + 0.2 * (latency - r.latency_s);
    r.last_stamp_s = checked.stamp_s;
    ++r.count;
  }
  pending_[pending_count_].sample = checked;
  pending_[pending_count_].receive_time_s = receive_time_s;
  pending_[pending_count_].source_slot = slot;
  ++pending_count_;
  newest_state_stamp_ = std::max(newest_state_stamp_, checked.stamp_s);
  return result;
}

bool DockingController::offer_joint_state(const JointStateSample& sample, double receive_time_s) {
  (void)receive_time_s;
  const int n = chain_.dof();
  if (!std::isfinite(sample.stamp_s) || !finite_joints(sample.q, n)) return false;
  if (sample.qd.size() != 0 && !finite_joints(sample.qd, n)) return false;
  const std::lock_guard lock(handoff_mutex_);
  if (has_joint_state_ && !(sample.stamp_s > joint_state_.stamp_s)) return false;
  joint_state_ = sample;
  if (joint_state_.qd.size() == 0) joint_state_.qd = solver::JointVector::Zero(n);
  has_joint_state_ = true;
  return true;
}

// ---- commands ---------------------------------------------------------------------------------

CommandOutcome DockingController::refuse(std::string message) {
  const std::lock_guard lock(command_mutex_);
  return {false, std::move(message), phase_};
}

CommandOutcome DockingController::start(const solver::ApproachDirection& direction, double now_s) {
  (void)now_s;
  {
    const std::lock_guard lock(command_mutex_);
    const PhaseTransition t = next_phase(phase_, PhaseEvent::kStart);
    if (t.kind != TransitionKind::kTransition) return {false, std::string(t.reason), phase_};
  }
  if (worker_busy_.load(std::memory_order_acquire)) {
    return refuse("refused: START while the previous preparation solve is still running");
  }
  solver::JointVector q_start;
  {
    const std::lock_guard lock(handoff_mutex_);
    if (!has_joint_state_ && !shared_started_) {
      return refuse("refused: START before any joint state arrived on the joint-state topic");
    }
    q_start = shared_started_ ? shared_commanded_q_ : joint_state_.q;
  }
  PlanQuery query;
  query.heading_rad = direction.heading();
  query.pitch_rad = direction.pitch();
  query.nominal = options_.nominal;
  const PlanAnswer answer = lookup_.answer(query);
  if (answer.status != PlanStatus::kOk || !answer.nominal) {
    return refuse(fmt::format("refused: START for heading {:.3f} deg, pitch {:.3f} deg: {} ({})",
                         direction.heading() * kRadToDeg, direction.pitch() * kRadToDeg,
                         std::string(to_string(answer.status)).c_str(), answer.message.c_str()));
  }
  auto setup = std::make_unique<RunSetup>();
  setup->direction.emplace(answer.heading_rad, answer.pitch_rad);
  setup->direction_index = lookup_.nearest(answer.heading_rad, answer.pitch_rad).first;
  setup->q_nominal = solver::JointVector::Map(answer.nominal->q.data(),
                                              static_cast<Eigen::Index>(answer.nominal->q.size()));
  setup->s_nominal_m = answer.nominal->s_m;
  const solver::JointVector q_nominal = setup->q_nominal;
  solver::JointVector safe_q = q_start, safe_qd = solver::JointVector::Zero(chain_.dof());
  step_.make_safe(&safe_q, &safe_qd);
  CommandOutcome outcome;
  std::uint64_t run = 0;
  {
    const std::lock_guard lock(command_mutex_);
    const PhaseTransition t = next_phase(phase_, PhaseEvent::kStart);
    if (t.kind != TransitionKind::kTransition) return {false, std::string(t.reason), phase_};
    run = command_epoch_ + 1;
    setup->run = run;
    setup_ = std::move(setup);
    worker_busy_.store(true, std::memory_order_release);
    phase_ = t.to;
    reason_ = t.reason.data();
    detail_[0] = '\0';
    ++changes_;
    ++command_epoch_;
    outcome = {true, std::string(t.reason), phase_};
  }
  // The previous worker has finished (worker_busy_ was false); worker_mutex_ keeps two STARTs
  // racing through reset from touching the thread object at once.
  const std::lock_guard worker_lock(worker_mutex_);
  if (worker_.joinable()) worker_.join();
  worker_ = std::thread(&DockingController::run_preparation, this, run, safe_q, q_nominal);
  return outcome;
}

CommandOutcome DockingController::command(PhaseEvent event, double now_s) {
  (void)now_s;
  const std::lock_guard lock(command_mutex_);
  const PhaseTransition t = next_phase(phase_, event);
  if (t.kind != TransitionKind::kTransition) return {false, std::string(t.reason), phase_};
  if (t.to != phase_) ++changes_;
  phase_ = t.to;
  reason_ = t.reason.data();
  detail_[0] = '\0';
  ++command_epoch_;
  return {true, std::string(t.reason), phase_};
}

CommandOutcome DockingController::abort(double now_s) { return command(PhaseEvent::kAbort, now_s); }
CommandOutcome DockingController::reset(double now_s) { return command(PhaseEvent::kReset, now_s); }
CommandOutcome DockingController::shutdown(double now_s) {
  return command(PhaseEvent::kShutdown, now_s);
}

// The worker: the preparation motion from the start configuration to the nominal docking pose.
void DockingController::run_preparation(std::uint64_t run, solver::JointVector q_start,
                                        solver::JointVector q_nominal) {
  auto result = std::make_unique<Preparation>();
  Preparation& out = *result;
  out.run = run;
  try {
    if (clearance_ != nullptr) {
      solver::PreparationPlanner planner(chain_, *clearance_, options_.preparation);
      solver::PreparationOutput plan;
      if (planner.plan(q_start, q_nominal, &plan) == solver::MotionResult::kOk) {
        out.trajectory = std::move(plan.trajectory);
        out.ok = true;
      } else {
        out.message = plan.message;
      }
    } else {
      solver::MotionInput request;
      request.q0 = q_start;
      request.qf = q_nominal;
      solver::SynchronizedProfile profile;
      if (solver::synchronized_profile(limits_, request, &profile, &out.message) ==
          solver::MotionResult::kOk) {
        out.trajectory = solver::JointTrajectory::FromProfile(profile);
        out.ok = true;
      }
    }
  } catch (const std::exception& e) {
    out.message = e.what();
  }
  // Hand-off: the tick takes published_ by a pointer swap; what it gave back is freed here, on the
  // worker, outside the lock.
  std::unique_ptr<Preparation> retired;
  {
    const std::lock_guard lock(preparation_mutex_);
    retired = std::move(retired_);
    retired_ = std::move(published_);
    published_ = std::move(result);
  }
  retired.reset();
  worker_busy_.store(false, std::memory_order_release);
}

// The re-plan worker: waits for a request, solves the interception from the commanded state the
// tick handed over, publishes the result. Its InterceptionPlanner lives on this thread only.
void DockingController::replan_worker() {
  std::optional<solver::InterceptionPlanner> planner;
  ReplanRequest request;
  for (;;) {
    {
      std::unique_lock lock(replan_request_mutex_);
      replan_cv_.wait(lock, [&] { return replan_stop_ || replan_request_pending_; });
      if (replan_stop_) return;
      request = *replan_request_;
      replan_request_pending_ = false;
    }
    auto result = std::make_unique<Replan>();
    Replan& out = *result;
    out.id = request.id;
    out.epoch = request.epoch;
    out.t0_s = request.t0_s;
    try {
      if (!planner) planner.emplace(chain_, options_.interception);
      solver::InterceptionInput in;
      in.q0 = request.q0;
      in.v0 = request.v0;
      in.vehicle = request.vehicle;
      in.horizon_s = request.horizon_s;
      solver::InterceptionOutput plan;
      if (planner->plan(in, &plan) == solver::MotionResult::kOk) {
        out.trajectory = std::move(plan.trajectory);
        out.T_s = plan.T_s;
        out.p_dock_m = plan.p_dock_m;
        out.ok = true;
      } else {
        out.message = plan.message;
      }
      out.solve_ms = plan.solve_ms;
    } catch (const std::exception& e) {
      out.message = e.what();
    }
    std::unique_ptr<Replan> retired;
    {
      const std::lock_guard lock(replan_result_mutex_);
      retired = std::move(replan_retired_);
      replan_retired_ = std::move(replan_published_);
      replan_published_ = std::move(result);
    }
    retired.reset();
    replan_busy_.store(false, std::memory_order_release);
  }
}

// ---- the tick ---------------------------------------------------------------------------------

TickResult DockingController::tick(double now_s, Setpoint* out) {
  try {
    return tick_impl(now_s, out);
  } catch (...) {
    // Nothing in the tick should throw; if something does, hold and fall back rather than let a
    // control thread die with the arm moving.
    hold(dt_nominal_);
    apply_event(PhaseEvent::kInternalError, seen_epoch_);
    TickResult r;
    if (started_ && out != nullptr) {
      out->seq = ++seq_;
      out->stamp_s = last_now_;
      out->q = cmd_q_;
      out->qd = cmd_qd_;
      out->qdd = cmd_qdd_;
      r.wrote_setpoint = true;
    }
    r.phase = tick_phase_;
    return r;
  }
}

void DockingController::drain_inputs() {
  {
    const std::lock_guard lock(handoff_mutex_);
    drained_count_ = pending_count_;
    for (int k = 0; k < pending_count_; ++k) {
      drained_[k].sample.stamp_s = pending_[k].sample.stamp_s;
      drained_[k].sample.p_DV = pending_[k].sample.p_DV;
      drained_[k].sample.q_DV = pending_[k].sample.q_DV;
      drained_[k].sample.v_DV_mps = pending_[k].sample.v_DV_mps;
      drained_[k].sample.omega_rps = pending_[k].sample.omega_rps;
      drained_[k].sample.covariance = pending_[k].sample.covariance;
      drained_[k].sample.has_velocity = pending_[k].sample.has_velocity;
      drained_[k].receive_time_s = pending_[k].receive_time_s;
      drained_[k].source_slot = pending_[k].source_slot;
    }
    tick_rates_ = rates_;
    tick_rate_count_ = rate_count_;
    pending_count_ = 0;
    joint_copy_valid_ = has_joint_state_;
    if (has_joint_state_) {
      joint_copy_.stamp_s = joint_state_.stamp_s;
      joint_copy_.q = joint_state_.q;
      joint_copy_.qd = joint_state_.qd;
    }
    shared_commanded_q_ = cmd_q_;
    shared_started_ = started_;
  }
  for (int k = 0; k < drained_count_; ++k) {
    const EstimatorUpdate u = estimator_.update(drained_[k].sample, drained_[k].receive_time_s);
    if (u == EstimatorUpdate::kUpdated) updated_source_ = drained_[k].source_slot;
  }
}

void DockingController::enter_phase(Phase phase, double now_s) {
  phase_t0_ = now_s;
  ++phase_entries_;  // a re-plan in flight now arrives stale
  replan_active_ = false;
  switch (phase) {
    case Phase::kPreparation:
      preparation_picked_ = false;
      preparation_t0_ = -1.0;
      break;
    case Phase::kServoing:
      target_q_ = cmd_q_;
      target_qd_.setZero();
      target_s_ = run_->s_nominal_m;
      ik_failures_ = 0;
      capture_held_s_ = 0.0;
      grace_t0_ = now_s;
      reach_until_s_ = -INFINITY;
      seen_restarts_ = estimator_.restarts();
      smoothed_valid_ = false;  // the blend starts from the filter's estimate
      filtered_valid_ = false;  // the prediction filter starts at the first prediction
      break;
    case Phase::kFallback:
      fallback_stage_ = FallbackStage::kHolding;
      break;
    default:
      break;
  }
  tracking_ = phase == Phase::kServoing || phase == Phase::kDocking;
  if (!tracking_) tracking_error_m_ = 0.0;
}

void DockingController::hold(double dt) {
  step_.hold(cmd_q_, cmd_qd_, dt, &step_out_);
  cmd_q_ = step_out_.q;
  cmd_qd_ = step_out_.qd;
  cmd_qdd_ = step_out_.qdd;
  last_step_ = solver::OnlineResult::kWorking;
}

void DockingController::step_toward(const solver::JointVector& q, const solver::JointVector& qd,
                                    double dt) {
  solver::OnlineInput in;
  in.q = cmd_q_;
  in.qd = cmd_qd_;
  in.qdd = cmd_qdd_;
  in.target_q = q;
  in.target_qd = qd;
  in.dt_s = dt;
  last_step_ = step_.update(in, &step_out_);
  cmd_q_ = step_out_.q;
  cmd_qd_ = step_out_.qd;
  cmd_qdd_ = step_out_.qdd;
}

std::optional<PhaseEvent> DockingController::tick_preparation(double now_s, double dt) {
  if (!preparation_picked_) {
    const std::lock_guard lock(preparation_mutex_);
    if (published_ && published_->run == run_->run) {
      std::swap(preparation_, published_);
      preparation_picked_ = true;
    }
  }
  if (preparation_picked_ && preparation_t0_ < 0.0) {
    preparation_t0_ = now_s;
    if (!preparation_->ok) {
      hold(dt);
      return PhaseEvent::kPreparationFailed;
    }
  }
  if (!preparation_picked_) {
    hold(dt);
    return std::nullopt;
  }
  const solver::JointTrajectory& trajectory = preparation_->trajectory;
  // The plan's state at the start of this step, moving at its velocity: the online step's target.
  const double t = now_s - preparation_t0_;
  solver::JointVector q(chain_.dof()), qd(chain_.dof());
  trajectory.sample(t, q.data(), qd.data(), nullptr);
  step_toward(q, qd, dt);
  if (t + dt >= trajectory.duration() && last_step_ == solver::OnlineResult::kReached) {
    return PhaseEvent::kPreparationDone;
  }
  return std::nullopt;
}

template <typename... Args>
void DockingController::set_detail(fmt::format_string<Args...> pattern, Args&&... args) {
  format_into(pending_detail_, pattern, std::forward<Args>(args)...);
}

// The vehicle's state: fresh, on a path of Q, drifting slower than that path's metric allows.
std::optional<PhaseEvent> DockingController::judge_vehicle(double now_s) {
  const RunSetup& run = *run_;
  const double state_age = now_s - estimator_.stamp();
  int timeout_source = -1;
  state_timeout_now_s_ = state_timeout(now_s, &timeout_source);
  if (!estimator_.initialised() || state_age > state_timeout_now_s_) {
    stale_detail(estimator_.initialised() ? state_age : INFINITY, timeout_source);
    return PhaseEvent::kVehicleStateStale;
  }
  blend_estimate(now_s);
  const VehicleEstimate& estimate = estimate_;
  const DirectionAnalysis& direction =
      analysis_.directions[static_cast<std::size_t>(run.direction_index)];
  PredictionOptions prediction_options;
  prediction_options.max_capture_time_s = options_.max_capture_time_s;
  prediction_options.max_drift_std_m = options_.max_drift_std_m;
  prediction_options.model = options_.prediction;
  prediction_ = predict_path(estimate, *run.direction, p_DR_, target_s_,
                             options_.delay_compensation ? estimate.latency_s : 0.0, direction,
                             prediction_options);
  // The safety check judges the filter's own velocity, not the blended one: blending must not
  // delay a fallback by up to a fix period.
  {
    const solver::ApproachDirection& d = *run.direction;
    const Eigen::Vector3d v = estimator_velocity_;
    prediction_.lateral_speed_mps = std::hypot(d.h().dot(v), d.w().dot(v));
  }
  const PathPrediction& p = prediction_;
  if (!p.current.in_guaranteed_region) {
    set_detail("path (u, v) = ({:.3f}, {:.3f}) m, m(P) = {:.3f} m/s", p.u_m, p.v_m, p.current.metric_mps);
    return PhaseEvent::kVehicleLeftRegion;
  }
  // The first fix of a position-only source says nothing about velocity: judge from the second.
  const double allowed = (1.0 - options_.lateral_speed_margin) * p.current.metric_mps;
  const double confident =
      p.lateral_speed_mps - options_.lateral_speed_sigmas * p.lateral_speed_std_mps;
  if (estimator_.updates() >= 1 && confident > allowed) {
    set_detail("{:.3f} m/s ({:.3f} m/s less {:.1f} sigma) > (1 - margin) m(P) = {:.3f} m/s, m(P) = "
               "{:.3f} m/s", confident, p.lateral_speed_mps, options_.lateral_speed_sigmas,
               allowed, p.current.metric_mps);
    return PhaseEvent::kLateralSpeedExceeded;
  }
  if (!std::isfinite(p.predicted_u_m) || !std::isfinite(p.predicted_v_m)) {
    set_detail("predicted path (u, v) = ({:g}, {:g}) m is not finite", p.predicted_u_m,
               p.predicted_v_m);
    return PhaseEvent::kNoDockingPose;
  }
  return std::nullopt;
}

// The timeout in force (ControllerOptions::state_timeout_s): fixed, or derived from the promptest
// live source; *source is its slot in tick_rates_ (-1: fixed, or no measured period yet).
double DockingController::state_timeout(double now_s, int* source) const {
  *source = -1;
  if (options_.state_timeout_s > 0.0) return options_.state_timeout_s;
  double best = INFINITY;
  for (int k = 0; k < tick_rate_count_; ++k) {
    const SourceRate& r = tick_rates_[k];
    if (r.count < 2 || now_s - r.last_stamp_s > options_.state_timeout_max_s) continue;
    const double allowance = options_.state_timeout_periods * r.period_s + r.latency_s;
    if (allowance < best) {
      best = allowance;
      *source = k;
    }
  }
  if (*source < 0) return options_.state_timeout_min_s;
  return std::clamp(best, options_.state_timeout_min_s, options_.state_timeout_max_s);
}

// The staleness reason, with where the timeout came from. A fixed timeout that even the promptest
// source cannot meet (its period plus its latency exceed it) says so and what to raise.
void DockingController::stale_detail(double state_age_s, int timeout_source) {
  if (options_.state_timeout_s <= 0.0) {
    if (timeout_source >= 0) {
      const SourceRate& r = tick_rates_[timeout_source];
      set_detail("newest vehicle state {:.3f} s old (state timeout {:.3f} s: {:g} periods of source "
                 "'{}', every {:.2f} s, + {:.2f} s latency)",
                 state_age_s, state_timeout_now_s_, options_.state_timeout_periods, r.name.data(),
                 r.period_s, r.latency_s);
    } else {
      set_detail("newest vehicle state {:.3f} s old (state timeout {:.3f} s: no live source with a "
                 "measured period)",
                 state_age_s, state_timeout_now_s_);
    }
    return;
  }
  int best = -1;
  for (int k = 0; k < tick_rate_count_; ++k) {
    const SourceRate& r = tick_rates_[k];
    if (r.count < 2) continue;
    if (best < 0 || r.period_s + r.latency_s <
                        tick_rates_[best].period_s + tick_rates_[best].latency_s) {
      best = k;
    }
  }
  if (best >= 0) {
    const SourceRate& r = tick_rates_[best];
    const double needed = r.period_s + r.latency_s;
    if (needed > options_.state_timeout_s) {
      set_detail("newest vehicle state {:.3f} s old (state_timeout_s = {:.3f}); source '{}' arrives "
                 "every {:.2f} s, {:.2f} s late: raise --state-timeout above its period + latency, "
                 "{:.2f} s",
                 state_age_s, options_.state_timeout_s, r.name.data(), r.period_s, r.latency_s,
                 needed);
      return;
    }
  }
  set_detail("newest vehicle state {:.3f} s old (state_timeout_s = {:.3f})", state_age_s,
             options_.state_timeout_s);
}

// estimate_ = the filter's estimate at now, with the innovation of its latest update blended in
// over the source's period: between the fixes of a slow source the predicted path then moves
// smoothly from where it was toward where the filter says, instead of jumping at each fix.
void DockingController::blend_estimate(double now_s) {
  // Without delay compensation the estimate stays at its newest fix: where the vehicle was.
  const double t_estimate = options_.delay_compensation ? now_s : estimator_.stamp();
  estimate_ = estimator_.predict(t_estimate);
  estimator_velocity_ = estimate_.v_mps;
  const bool restarted = estimator_.restarts() != seen_restarts_;
  const std::uint64_t updates = estimator_.updates();
  if (options_.innovation_blend_s == 0.0 || !smoothed_valid_ || restarted) {
    blend_p_.setZero();
    blend_v_.setZero();
    blend_s_ = 0.0;
  } else if (updates != seen_updates_) {
    double period = options_.innovation_blend_s;
    if (period < 0.0) {
      period = updated_source_ >= 0 && tick_rates_[updated_source_].count >= 2
                   ? std::min(2.0, tick_rates_[updated_source_].period_s)
                   : 0.0;
    }
    // The offset of where the blended estimate was heading from the new one, faded out from now.
    const Eigen::Vector3d p_was = smoothed_p_ + smoothed_v_ * (t_estimate - smoothed_t_);
    blend_p_ = p_was - estimate_.p_m;
    blend_v_ = smoothed_v_ - estimate_.v_mps;
    blend_t0_ = now_s;
    blend_s_ = std::max(0.0, period);
  }
  seen_updates_ = updates;
  const double w = blend_s_ > 0.0 ? std::max(0.0, 1.0 - (now_s - blend_t0_) / blend_s_) : 0.0;
  estimate_.p_m += w * blend_p_;
  estimate_.v_mps += w * blend_v_;
  smoothed_p_ = estimate_.p_m;
  smoothed_v_ = estimate_.v_mps;
  smoothed_t_ = t_estimate;
  smoothed_valid_ = true;
}

// The predicted path through a first-order low-pass (ControllerOptions::prediction_filter_s),
// exact for any dt: weight 1 − exp(−dt/τ) on the new prediction.
void DockingController::filter_prediction(double dt) {
  PathPrediction& p = prediction_;
  const bool restarted = estimator_.restarts() != filtered_restarts_;
  filtered_restarts_ = estimator_.restarts();
  const double tau = std::min(options_.prediction_filter_s, p.horizon_s);
  if (!filtered_valid_ || restarted || tau <= 0.0) {
    filtered_u_ = p.predicted_u_m;
    filtered_v_ = p.predicted_v_m;
    filtered_valid_ = true;
    return;
  }
  const double w = 1.0 - std::exp(-std::max(0.0, dt) / tau);
  filtered_u_ += w * (p.predicted_u_m - filtered_u_);
  filtered_v_ += w * (p.predicted_v_m - filtered_v_);
  p.predicted_u_m = filtered_u_;
  p.predicted_v_m = filtered_v_;
}

// Of the analysed poses of the nearest grid path, the one nearest the current target (in seconds
// of joint travel): the analysis's pose on the branch the target is on; -1 when there is none.
int DockingController::nearest_analysed_pose(const solver::ApproachPath& path) const {
  const DirectionAnalysis& direction =
      analysis_.directions[static_cast<std::size_t>(run_->direction_index)];
  const GridPathAssessment a = assess_grid_path(direction, path.u(), path.v());
  if (a.path_index < 0) return -1;
  const auto k = static_cast<std::size_t>(a.path_index);
  int best = -1;
  double best_s = INFINITY;
  for (int i = direction.first_pose[k]; i < direction.first_pose[k + 1]; ++i) {
    const auto& q = direction.poses[static_cast<std::size_t>(i)].q;
    double t = 0.0;
    for (int j = 0; j < chain_.dof(); ++j) t = std::max(t, std::abs(q[j] - target_q_[j]) / velocity_limits_[j]);
    if (t < best_s) {
      best_s = t;
      best = i;
    }
  }
  return best;
}

// Warm IK on the predicted path, continuing the branch the target is on: from the current target
// (the previous tick's solution), else from the commanded joints, else from the analysed pose of
// the nearest grid path nearest the target (far from where the arm is, near a corner of Q, a few
// warm iterations may not converge where the analysis found a pose). Keeps the last target
// through a few failures. A new target farther than a joint can move in one tick (a branch
// change, or a jump along the redundant docking-pose curve) is taken only while SERVOING and when
// the arm can reach it at its limits before the vehicle arrives; the tracking-error bound then
// waits until it can have (reach_until_s_): the arm cannot be on it at once.
std::optional<PhaseEvent> DockingController::update_target(Phase phase, const solver::ApproachPath& path,
                                                           double now_s, double dt) {
  std::optional<solver::DockingPose> pose = poses_.solve_fast(path, target_q_);
  if (!pose) pose = poses_.solve_fast(path, cmd_q_);
  if (!pose) {
    const int analysed = nearest_analysed_pose(path);
    if (analysed >= 0) {
      const DirectionAnalysis& direction =
          analysis_.directions[static_cast<std::size_t>(run_->direction_index)];
      analysed_seed_ = direction.poses[static_cast<std::size_t>(analysed)].q;
      pose = poses_.solve_fast(path, analysed_seed_);
    }
  }
  const char* refused = nullptr;
  if (pose) {
    const solver::JointVector rate = (pose->q - target_q_) / dt;
    // Faster than a joint can move is a branch change or a jump, not the drift: no feed-forward.
    const bool drift = (rate.cwiseAbs().array() <= velocity_limits_.array()).all();
    if (!drift) {
      const double reach = time_to(pose->q);
      if (phase != Phase::kServoing) {
        refused = "a jump of the docking pose while grasping";
      } else if (reach > prediction_.time_to_capture_s) {
        refused = "a jump of the docking pose the arm cannot make before the vehicle arrives";
      } else {
        reach_until_s_ = std::max(reach_until_s_, now_s + reach + kReachMargin_s);
      }
    }
    if (refused == nullptr) {
      const double a = options_.target_velocity_smoothing;
      if (drift) {
        target_qd_ = (1.0 - a) * target_qd_ + a * rate;
      } else {
        target_qd_.setZero();
      }
      target_q_ = pose->q;
      target_s_ = pose->s_m;
      ik_failures_ = 0;
      return std::nullopt;
    }
  }
  target_qd_.setZero();
  if (++ik_failures_ < options_.ik_failure_ticks) return std::nullopt;
  if (refused != nullptr) {
    set_detail("path (u, v) = ({:.3f}, {:.3f}) m, {} ticks: {}", path.u(), path.v(), ik_failures_, refused);
  } else {
    set_detail("path (u, v) = ({:.3f}, {:.3f}) m, {} ticks without a pose", path.u(), path.v(),
               ik_failures_);
  }
  return PhaseEvent::kNoDockingPose;
}

// Tracking error, the capture trigger and the grasp timer.
std::optional<PhaseEvent> DockingController::judge_tracking(Phase phase,
                                                            const solver::ApproachPath& path,
                                                            double now_s, double dt) {
  // The TCP where the arm is (its joint state, else the command) to the predicted grasp point.
  const solver::JointVector& q_arm = joint_copy_valid_ ? joint_copy_.q : cmd_q_;
  const Eigen::Vector3d tcp = chain_.tip_pose(q_arm.data()).p_RT;
  tracking_error_m_ = (tcp - path.point(target_s_)).norm();
  const bool bound_applies =
      phase == Phase::kDocking ||
      (now_s - grace_t0_ >= options_.tracking_error_grace_s && now_s >= reach_until_s_);
  if (replan_active_) {
    // A plan arrives at the grasp point only when the vehicle does: until it ends the arm is
    // judged against the plan (a stalled arm leaves it), not against the grasp point.
    const double plan_error = (tcp - chain_.tip_pose(replan_q_.data()).p_RT).norm();
    if (bound_applies && plan_error > tracking_bound_m_) {
      set_detail("{:.3f} m from the re-plan's TCP > bound {:.3f} m", plan_error, tracking_bound_m_);
      return PhaseEvent::kTrackingErrorExceeded;
    }
  } else if (bound_applies && tracking_error_m_ > tracking_bound_m_) {
    set_detail("{:.3f} m > bound {:.3f} m", tracking_error_m_, tracking_bound_m_);
    return PhaseEvent::kTrackingErrorExceeded;
  }
  if (phase == Phase::kDocking) {
    if (now_s - phase_t0_ >= options_.grasp_time_s) return PhaseEvent::kGrasped;
    return std::nullopt;
  }
  const PathPrediction& p = prediction_;
  const bool in_reach = std::abs(p.distance_to_grasp_m) <= options_.capture_range_m &&
                        tracking_error_m_ <= options_.capture_tolerance_m;
  capture_held_s_ = in_reach ? capture_held_s_ + dt : 0.0;
  if (in_reach && capture_held_s_ >= options_.capture_dwell_s) {
    set_detail("distance {:.3f} m, tracking error {:.4f} m, held {:.2f} s", p.distance_to_grasp_m,
               tracking_error_m_, capture_held_s_);
    return PhaseEvent::kCaptureConditionsHeld;
  }
  return std::nullopt;
}

std::optional<PhaseEvent> DockingController::tick_servoing(Phase phase, double now_s, double dt) {
  if (const auto event = judge_vehicle(now_s)) {
    hold(dt);
    return event;
  }
  filter_prediction(dt);
  const solver::ApproachPath path(*run_->direction, prediction_.predicted_u_m,
                                  prediction_.predicted_v_m, p_DR_);
  // A restart of the filter is a real jump of the vehicle (consecutive fixes beyond the gate).
  const bool restarted = estimator_.restarts() != seen_restarts_;
  seen_restarts_ = estimator_.restarts();
  if (const auto event = update_target(phase, path, now_s, dt)) {
    hold(dt);
    return event;
  }
  // A jump of the IK target alone needs no re-plan: update_target takes only one the arm can
  // make before the vehicle arrives.
  if (phase == Phase::kServoing && restarted) {
    // The arm cannot be on the new path at once, as on entering SERVOING: the tracking-error
    // bound waits its grace again (a stalled arm is still caught once it has passed).
    grace_t0_ = now_s;
    maybe_request_replan(now_s, "the filter restarted");
  }
  pick_up_replan(now_s);
  if (!track_replan(now_s, dt)) step_toward(target_q_, target_qd_, dt);
  return judge_tracking(phase, path, now_s, dt);
}

// The slowest joint's least time from the commanded state to rest on q, s.
double DockingController::time_to(const solver::JointVector& q) const {
  double t = 0.0;
  for (int i = 0; i < chain_.dof(); ++i) {
    t = std::max(t, solver::minimum_joint_time(cmd_q_[i], cmd_qd_[i], q[i],
                                               limits_.velocity()[i], limits_.acceleration()[i]));
  }
  return t;
}

void DockingController::maybe_request_replan(double now_s, const char* why) {
  if (!options_.replan || replan_busy_.load(std::memory_order_acquire)) return;
  // The interception follows the vehicle's estimated velocity: not a position-only prediction.
  if (options_.prediction == PredictionModel::kPositionOnly) return;
  if (now_s - replan_requested_at_ < options_.replan_interval_s) return;
  // The interception parametrises the vehicle's path by its velocity: a still vehicle has none.
  if (!(estimate_.v_mps.norm() > 1e-3)) return;
  {
    const std::lock_guard lock(replan_request_mutex_);
    ReplanRequest& r = *replan_request_;
    r.id = ++replan_next_id_;
    r.epoch = phase_entries_;
    r.t0_s = now_s;
    r.q0 = cmd_q_;
    r.v0 = cmd_qd_;
    r.vehicle.p0_m = estimate_.p_m;  // the body origin is the grasp point
    r.vehicle.v_mps = estimate_.v_mps;
    r.vehicle.R_DG = run_->direction->R_DG(analysis_.study.vehicle_roll_rad);
    r.horizon_s = options_.max_capture_time_s;
    replan_request_pending_ = true;
    // Under the lock: the worker cannot finish (and clear it) before it is set.
    replan_busy_.store(true, std::memory_order_release);
  }
  replan_cv_.notify_one();
  replan_awaited_ = replan_next_id_;
  replan_requested_at_ = now_s;
  replan_cause_ = why;
  ++replans_requested_;
}

template <typename... Args>
void DockingController::drop_replan(fmt::format_string<Args...> pattern, Args&&... args) {
  format_into(replan_drop_, pattern, std::forward<Args>(args)...);
  replan_active_ = false;
  ++replans_dropped_;
}

// Takes the awaited plan when the worker has published it; drops it when it failed, belongs to
// an earlier phase, or comes too late to follow.
void DockingController::pick_up_replan(double now_s) {
  if (replan_awaited_ == 0) return;
  {
    const std::lock_guard lock(replan_result_mutex_);
    if (!replan_published_ || replan_published_->id != replan_awaited_) return;
    std::swap(replan_, replan_published_);
  }
  replan_awaited_ = 0;
  const Replan& p = *replan_;
  const double age = now_s - p.t0_s;
  if (!p.ok) {
    drop_replan("failed: {}", p.message.c_str());
  } else if (p.epoch != phase_entries_) {
    drop_replan("stale: requested in an earlier phase (picked up {:.3f} s later)", age);
  } else if (age > options_.replan_max_age_s) {
    drop_replan("stale: picked up {:.3f} s after its request (replan_max_age_s = {:.3f})", age,
                options_.replan_max_age_s);
  } else if (age >= p.trajectory.duration()) {
    drop_replan("stale: its {:.3f} s trajectory ended before the pick-up {:.3f} s later",
                p.trajectory.duration(), age);
  } else {
    replan_active_ = true;
    ++replans_;
  }
}

// One step along the active plan (the online step toward its state now, as in PREPARATION);
// false when there is none, it has ended, or it no longer agrees with the prediction.
bool DockingController::track_replan(double now_s, double dt) {
  if (!replan_active_) return false;
  const Replan& p = *replan_;
  // Where the prediction puts the vehicle when the plan intercepts it, against the plan's point.
  const Eigen::Vector3d predicted = estimate_.p_m + estimate_.v_mps * (p.t0_s + p.T_s - now_s);
  const Eigen::Vector3d off = predicted - p.p_dock_m;
  const solver::ApproachDirection& d = *run_->direction;
  const double lateral = std::hypot(d.h().dot(off), d.w().dot(off));
  if (lateral > options_.replan_agreement_m) {
    drop_replan("disagrees: the prediction is {:.3f} m from its interception point "
                "(replan_agreement_m = {:.3f})", lateral, options_.replan_agreement_m);
    return false;
  }
  const double t = now_s - p.t0_s;
  if (t >= p.trajectory.duration()) {
    replan_active_ = false;  // done: the arm is at the docking pose; servo on from there
    return false;
  }
  solver::JointVector qd(chain_.dof());
  replan_q_.resize(chain_.dof());
  p.trajectory.sample(t, replan_q_.data(), qd.data(), nullptr);
  step_toward(replan_q_, qd, dt);
  return true;
}

void DockingController::tick_fallback(double dt, bool joints_stale) {
  // Without joint feedback the arm only holds: retreating blind could hit what it cannot see.
  if (fallback_stage_ == FallbackStage::kHolding || joints_stale) {
    hold(dt);
    if (cmd_qd_.cwiseAbs().maxCoeff() < 1e-9) fallback_stage_ = FallbackStage::kRetreating;
    return;
  }
  step_toward(run_->q_nominal, solver::JointVector::Zero(chain_.dof()), dt);
}

void DockingController::apply_event(std::optional<PhaseEvent> event,
                                    std::uint64_t command_epoch_seen) {
  if (!event) return;
  const std::lock_guard lock(command_mutex_);
  // A command since this tick read the phase wins; the next tick judges again.
  if (command_epoch_ != command_epoch_seen) return;
  const PhaseTransition t = next_phase(phase_, *event);
  if (t.kind != TransitionKind::kTransition || is_command(*event)) return;
  if (t.to != phase_) ++changes_;
  phase_ = t.to;
  reason_ = t.reason.data();
  detail_ = pending_detail_;
}

TickResult DockingController::tick_impl(double now_s, Setpoint* out) {
  // The clock: a NaN or backward now keeps time moving at the nominal rate / not at all.
  if (!std::isfinite(now_s)) now_s = last_now_ + dt_nominal_;
  if (started_ && now_s < last_now_) now_s = last_now_;
  const double dt = started_ ? now_s - last_now_ : dt_nominal_;
  last_now_ = now_s;

  drain_inputs();
  Phase phase;
  std::uint64_t epoch;
  bool new_run = false;
  {
    const std::lock_guard lock(command_mutex_);
    phase = phase_;
    epoch = command_epoch_;
    seen_epoch_ = epoch;
    if (setup_ && setup_->direction) {
      std::swap(run_, setup_);  // no allocation: two RunSetups trade places
      setup_->direction.reset();
      new_run = true;
    }
  }
  if (new_run && !started_) {
    // The first run starts the command stream at the measured joints.
    cmd_q_ = joint_copy_valid_ ? joint_copy_.q : run_->q_nominal;
    cmd_qd_ = joint_copy_valid_ ? joint_copy_.qd : solver::JointVector::Zero(chain_.dof());
    step_.make_safe(&cmd_q_, &cmd_qd_);
    cmd_qdd_.setZero();
    started_ = true;
  }
  TickResult result;
  result.phase_changed = phase != tick_phase_ || new_run;
  if (phase != tick_phase_ || new_run) enter_phase(phase, now_s);
  tick_phase_ = phase;
  if (!started_) {
    result.phase = phase;
    publish_status();
    return result;
  }
  // A dt of 0 (a repeated now) still emits a setpoint: the same state again, a new seq.
  const double step_dt = dt > 0.0 ? dt : 0.0;

  std::optional<PhaseEvent> event;
  pending_detail_[0] = '\0';
  const bool joints_stale =
      !joint_copy_valid_ || now_s - joint_copy_.stamp_s > options_.joint_state_timeout_s;
  if (step_dt == 0.0) {
    // Nothing to integrate.
  } else if (is_active(phase) && joints_stale) {
    hold(step_dt);
    set_detail("newest joint state {:.3f} s old (joint_state_timeout_s = {:.3f})",
               joint_copy_valid_ ? now_s - joint_copy_.stamp_s : INFINITY,
               options_.joint_state_timeout_s);
    event = PhaseEvent::kJointStatesStale;
  } else if (phase == Phase::kPreparation) {
    event = tick_preparation(now_s, step_dt);
  } else if (phase == Phase::kServoing || phase == Phase::kDocking) {
    event = tick_servoing(phase, now_s, step_dt);
  } else if (phase == Phase::kFallback) {
    tick_fallback(step_dt, joints_stale);
  } else {
    hold(step_dt);
  }
  apply_event(event, epoch);
  {
    const std::lock_guard lock(command_mutex_);
    result.phase = phase_;
  }
  result.phase_changed = result.phase_changed || result.phase != phase;
  result.step = last_step_;
  if (out != nullptr) {
    out->seq = ++seq_;
    out->stamp_s = now_s;
    out->q = cmd_q_;
    out->qd = cmd_qd_;
    out->qdd = cmd_qdd_;
    result.wrote_setpoint = true;
  }
  publish_status();
  return result;
}

void DockingController::publish_status() {
  const std::lock_guard lock(status_mutex_);
  StatusSnapshot& s = status_numbers_;
  s.tracking_error_m = tracking_ ? tracking_error_m_ : 0.0;
  s.in_guaranteed_region = tracking_ && prediction_.current.in_guaranteed_region;
  s.lateral_speed_mps = prediction_.lateral_speed_mps;
  s.metric_mps = prediction_.current.metric_mps;
  s.time_to_capture_s = prediction_.time_to_capture_s;
  s.state_timeout_s = state_timeout_now_s_;
  s.distance_to_grasp_m = prediction_.distance_to_grasp_m;
  s.gated_samples = estimator_.gated();
  s.replans_requested = replans_requested_;
  s.replans = replans_;
  s.replans_dropped = replans_dropped_;
  status_replan_drop_ = replan_drop_;
  status_replan_cause_ = replan_cause_;
  if (run_ && run_->direction_index >= 0) {
    const StudyDirection& d = analysis_.directions[static_cast<std::size_t>(run_->direction_index)].direction;
    s.heading_rad = d.heading_deg * std::numbers::pi / 180.0;
    s.pitch_rad = d.pitch_deg * std::numbers::pi / 180.0;
  }
  ++s.ticks;
}

StatusSnapshot DockingController::status() const {
  StatusSnapshot s;
  {
    const std::lock_guard lock(status_mutex_);
    s = status_numbers_;
    s.last_replan_drop = status_replan_drop_.data();
    s.last_replan_cause = status_replan_cause_;
  }
  {
    const std::lock_guard lock(command_mutex_);
    s.phase = phase_;
    s.changes = changes_;
    s.reason = reason_;
    if (detail_[0] != '\0') s.reason += std::string(": ") + detail_.data();
  }
  {
    const std::lock_guard lock(intake_mutex_);
    s.rejected_samples = intake_.rejected();
    s.last_rejection = last_rejection_;
  }
  return s;
}

}  // namespace dockplan::planner::docking
