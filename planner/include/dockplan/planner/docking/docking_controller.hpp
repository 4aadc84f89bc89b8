#pragma once
// The docking controller: the one class the DDS node drives. Listener
// threads offer vehicle and joint states, the command service starts, aborts and resets, and the
// control thread ticks once per cycle: stale checks → estimate and predict → preparation
// trajectory, or warm docking-pose IK on the predicted path → online limit step → setpoint.
// No DDS type appears here; the caller's clock is passed in (simulated or real, seconds).

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "dockplan/planner/analysis.hpp"
#include "dockplan/planner/docking/docking_phase.hpp"
#include "dockplan/planner/docking/path_prediction.hpp"
#include "dockplan/planner/docking/vehicle_estimator.hpp"
#include "dockplan/planner/docking/vehicle_state.hpp"
#include "dockplan/planner/plan_lookup.hpp"
#include "dockplan/solver/collision/clearance.hpp"
#include "dockplan/solver/ik/docking_pose.hpp"
#include "dockplan/solver/kinematics/approach_geometry.hpp"
#include "dockplan/solver/kinematics/kinematic_chain.hpp"
#include "dockplan/solver/motion/interception.hpp"
#include "dockplan/solver/motion/joint_trajectory.hpp"
#include "dockplan/solver/motion/online_step.hpp"
#include "dockplan/solver/motion/preparation_motion.hpp"

namespace dockplan::planner::docking {

/// Settings of DockingController; defaults in brackets, units in the names.
struct ControllerOptions {
  /// Control rate, Hz [100]: the nominal tick period 1/rate_hz of the online step.
  double rate_hz = 100.0;
  /// A vehicle state older than this (now − stamp of the newest accepted sample) is stale, s
  /// [0: derived from the navigation sources' measured rates, see state_timeout_periods]; > 0: this
  /// fixed timeout (`dockplan serve --state-timeout`).
  double state_timeout_s = 0.0;
  /// The derived timeout: this many arrival periods of the promptest live source plus its latency,
  /// both measured from the samples' stamps [2.5: one lost fix is tolerated, two in a row are
  /// stale]. A 1 Hz USBL 0.3 s late gets 2.8 s; a source silent for longer than
  /// state_timeout_max_s no longer counts as live.
  double state_timeout_periods = 2.5;
  /// ... at least this, s [0.5], and this until some source's period is measured (its second
  /// sample): a 10 Hz DVL-INS 0.05 s late (0.3 s) gets this floor.
  double state_timeout_min_s = 0.5;
  /// ... at most this, s [5]: a source slower than 0.5 Hz cannot keep an old state alive.
  double state_timeout_max_s = 5.0;
  /// Joint states older than this (now − stamp) are stale, s [0.25].
  double joint_state_timeout_s = 0.25;
  /// Largest plausible vehicle speed; faster samples are rejected, m/s [3].
  double max_speed_mps = 3.0;
  /// Grasping may start once the vehicle's grasp point is within this along-path distance of the
  /// docking pose's grasp point, m [0.05].
  double capture_range_m = 0.05;
  /// ... and the tracking error is below this, m [0.02] ...
  double capture_tolerance_m = 0.02;
  /// ... continuously for this long, s [0.1].
  double capture_dwell_s = 0.1;
  /// Time the gripper takes to close: DOCKING → DOCKED after it, s [0.5].
  double grasp_time_s = 0.5;
  /// FALLBACK when the tracking error exceeds this, m [0: the study's safety distance d_th].
  double tracking_error_bound_m = 0.0;
  /// The tracking-error bound applies only after this long in SERVOING, s [2]: entering SERVOING
  /// the arm is at the nominal pose, not yet on the vehicle's predicted path.
  double tracking_error_grace_s = 2.0;
  /// FALLBACK when the estimated lateral speed exceeds (1 − margin)·m(P) of the current path
  /// [0.1]. m(P) is the acceleration-aware metric (see DockingController).
  double lateral_speed_margin = 0.1;
  /// ... judged on the estimate less this many standard deviations of it (the filter's velocity
  /// covariance) [1]: a fallback needs the speed to exceed the metric with some confidence. A
  /// position-only 1 Hz source's velocity is uncertain by ~0.05 m/s, and its noise alone would
  /// otherwise trip the check; a DVL-INS's ~0.01 m/s barely delays it. 0: the estimate itself.
  double lateral_speed_sigmas = 1.0;
  /// Upper bound of the predicted time to capture, s [10].
  double max_capture_time_s = 10.0;
  /// The drift is extrapolated toward capture only as far as its 1σ (from the filter's velocity
  /// covariance) stays below this, m [0.05] (PredictionOptions::max_drift_std_m; 0: the whole
  /// horizon). A DVL-INS's drift is known to ~0.01 m/s and is extrapolated the whole way; a
  /// 1 Hz USBL's ~0.07 m/s only ~0.7 s: the arm then follows the path the vehicle is on.
  double max_drift_std_m = 0.05;
  /// What the predicted path at capture is extrapolated from [kVelocity: the estimated lateral
  /// velocity carries the path to the capture instant]. kPositionOnly: the docking pose of the
  /// path the vehicle is on now (the paper's servoing); the interception re-plan, which needs the
  /// vehicle's velocity, is then not used either.
  PredictionModel prediction = PredictionModel::kVelocity;
  /// Compensate the pipeline's delays [true]: the estimate is extrapolated from its newest fix to
  /// the tick's now, and the prediction horizon adds the measured latency (receive − stamp).
  /// false: the estimate at its newest fix is used as it stands (the vehicle where it was when
  /// last measured), as by a controller that does not model its delays.
  bool delay_compensation = true;
  /// Time constant of a first-order low-pass on the predicted path (u, v), s [2; 0: none], at
  /// most the prediction horizon (so that the filter has caught up with the latest prediction when
  /// the vehicle arrives). A velocity-based prediction seconds ahead carries the velocity
  /// estimate's noise times the horizon, fix by fix; with a constant drift the predicted path is a
  /// fixed point, which the filter passes without lag while it removes that noise. A drift that
  /// changes moves the predicted path, and the filter lags it by up to its time constant.
  /// Restarted on entering SERVOING and at a restart of the estimator (a real jump).
  double prediction_filter_s = 2.0;
  /// Consecutive ticks without a docking pose on the predicted path before FALLBACK [10]
  /// (the arm keeps its last target meanwhile).
  int ik_failure_ticks = 10;
  /// Each fix's innovation (the jump of the filter's position and velocity at an update) is
  /// blended in linearly over this long, so the predicted path does not jump at every fix of a
  /// slow source, s [-1: the measured period of the source that sent the fix, at most 2 s; 0:
  /// no blending]. A restart of the filter (a real jump of the vehicle) is never blended.
  double innovation_blend_s = -1.0;
  /// Weight of a new IK target's rate in the filtered target velocity fed to the online step
  /// [0.2]: the rate of successive IK solutions is noisy, its mean is the drift.
  double target_velocity_smoothing = 0.2;
  /// START is refused for a direction farther than this from every analysed one, rad [5°].
  double max_direction_error_rad = 0.0872664626;
  /// The optimal approach path whose nominal docking pose PREPARATION moves to [kInscribed].
  NominalPath nominal = NominalPath::kInscribed;
  /// The Kalman filter of the vehicle state.
  EstimatorOptions estimator;
  /// The preparation motion (used when a clearance model is given).
  solver::PreparationOptions preparation;
  /// Re-plan with Ipopt when the predicted docking pose jumps [true]: the filter restarted after
  /// a real jump of the vehicle. (A jump of the IK target alone, a branch change or a step along
  /// the docking-pose curve, is followed by the online step, and only when the arm can make it at
  /// its limits before the vehicle arrives; else the tick counts an IK failure and keeps its
  /// target.) The time-optimal interception (solver::
  /// InterceptionPlanner) is solved on the controller's re-plan worker from the commanded state;
  /// the tick keeps servoing meanwhile and tracks the finished plan while it agrees with the
  /// prediction. false: the online step alone follows every jump. The plan arrives at the grasp
  /// point when the vehicle does (its T is the vehicle's arrival, and among the motions with
  /// that T it is the smoothest), so while one is tracked the tracking-error bound judges the arm
  /// against the plan's TCP, not against the grasp point it reaches only at T. Measured on the
  /// loop test's 0.2 m jump: both dock, the error peaks at 0.18 m with and without the plan (the
  /// jump itself), its mean in SERVOING is 0.048 m with the plan and 0.031 m with the online step
  /// alone, which closes the gap sooner.
  bool replan = true;
  /// A plan is tracked only while the point where it intercepts the vehicle (p(T)) lies within
  /// this distance, in the projection plane, of where the current prediction puts the vehicle at
  /// that time, m [0.05]; beyond it the plan is dropped and the online step servos on.
  double replan_agreement_m = 0.05;
  /// A finished plan picked up later than this after its request is stale and dropped, s [0.5]:
  /// the arm has servoed on meanwhile and the plan starts from a state long gone.
  double replan_max_age_s = 0.5;
  /// Least time between two re-plan requests, s [0.5]: a vehicle jumping back and forth must not
  /// keep the worker busy with plans that are dropped before they arrive.
  double replan_interval_s = 0.5;
  /// The interception solve of a re-plan. Its horizon is max_capture_time_s.
  solver::InterceptionOptions interception;
};

/// The arm's measured joint state, chain order. qd may be empty (not measured).
struct JointStateSample {
  double stamp_s = 0.0;  ///< s, caller's clock
  solver::JointVector q;   ///< rad (m)
  solver::JointVector qd;  ///< rad/s (m/s)
};

/// One joint setpoint: the commanded state, within every limit, never NaN.
struct Setpoint {
  std::uint64_t seq = 0;  ///< strictly increasing
  double stamp_s = 0.0;   ///< the tick's now_s
  solver::JointVector q, qd, qdd;
};

/// The answer to a command: accepted or refused ("refused: START while SERVOING"), and the phase
/// after it.
struct CommandOutcome {
  bool accepted = false;
  std::string message;
  Phase phase = Phase::kIdle;
};

/// What an operator sees (DockingStatus).
struct StatusSnapshot {
  Phase phase = Phase::kIdle;
  std::string reason;  ///< why this phase was entered, with the numbers that decided it
  double tracking_error_m = 0.0;  ///< TCP to predicted grasp point, m (0 when not tracking)
  bool in_guaranteed_region = false;  ///< the vehicle's current path is in Q
  double lateral_speed_mps = 0.0;     ///< estimated lateral speed in the projection plane, m/s
  double metric_mps = 0.0;            ///< m(P) at the current path, m/s
  double time_to_capture_s = 0.0;     ///< predicted, s
  /// The vehicle-state timeout in force, s: ControllerOptions::state_timeout_s, or derived from
  /// the sources' rates (0 before the first SERVOING tick).
  double state_timeout_s = 0.0;
  double distance_to_grasp_m = 0.0;   ///< along-path distance still to go, m
  /// The analysed approach direction the current (or last) run docks on, rad (0 before a START).
  double heading_rad = 0.0;
  double pitch_rad = 0.0;
  std::uint64_t rejected_samples = 0;  ///< vehicle states refused by the intake
  std::uint64_t gated_samples = 0;     ///< accepted states the filter's gate skipped as outliers
  std::string last_rejection;          ///< the latest intake message ("" when none)
  std::uint64_t changes = 0;           ///< increments at every phase change
  std::uint64_t ticks = 0;
  /// Re-plans (ControllerOptions::replan) handed to the worker since construction.
  std::uint64_t replans_requested = 0;
  /// Re-plans the tick picked up and started tracking.
  std::uint64_t replans = 0;
  /// Re-plans dropped: failed, stale on arrival, or no longer agreeing with the prediction.
  std::uint64_t replans_dropped = 0;
  /// Why the latest re-plan was dropped ("" when none), e.g. "stale: picked up 0.62 s after its
  /// request (replan_max_age_s = 0.5)".
  std::string last_replan_drop;
  /// What started the latest re-plan ("" when none): "the filter restarted".
  std::string last_replan_cause;
};

/// What one tick did.
struct TickResult {
  bool wrote_setpoint = false;  ///< false only before the first START
  Phase phase = Phase::kIdle;   ///< after the tick
  bool phase_changed = false;   ///< this tick (or a command since the last) changed the phase
  solver::OnlineResult step = solver::OnlineResult::kWorking;
};

/// The docking controller. How a node drives it:
///   listener threads:  controller.offer_vehicle_state(sample, now());  // AuvState → sample
///                      controller.offer_joint_state(joints, now());     // JointState → sample
///   command service:   reply with controller.start(direction, now()) / abort / reset
///   control thread:    every 1/rate_hz: if (controller.tick(now(), &sp).wrote_setpoint) publish sp;
///                      publish controller.status() when TickResult::phase_changed (and at the
///                      status rate).
/// The lateral-speed check compares the filter's lateral speed
/// |(u̇, v̇)| with m(P) of the vehicle's current grid path under the arm's acceleration limits:
/// when the analysis's study is not acceleration_aware, the constructor re-scores its poses
/// with rest-to-rest transfer times (evaluate_direction), so Q, the optimal paths and the
/// nominal poses are those that hold on the real arm (docs/design.md "Words", the dockability metric).
/// The controller owns one re-plan worker thread for its lifetime (ControllerOptions::replan),
/// which waits on a condition variable and solves one interception at a time.
class DockingController {
 public:
  /// chain, analysis and clearance (may be null: no collision checking, the preparation motion is
  /// the analytic synchronized profile) must outlive the controller. Throws std::invalid_argument
  /// naming the option and the value for bad options, or when the analysis is for another chain.
  DockingController(const solver::KinematicChain& chain, const Analysis& analysis,
                    const solver::ClearanceModel* clearance, const ControllerOptions& options);
  ~DockingController();
  DockingController(const DockingController&) = delete;
  DockingController& operator=(const DockingController&) = delete;

  /// Thread-safe (DDS listener threads): validates and queues the sample for the next tick.
  IntakeResult offer_vehicle_state(const VehicleStateSample& sample, double receive_time_s);
  /// Thread-safe: false (and ignored) for a wrong size, a NaN, or a stamp not after the last.
  bool offer_joint_state(const JointStateSample& sample, double receive_time_s);

  /// Thread-safe commands. start() refuses when busy (by the phase table), when no joint state
  /// has arrived, when the previous preparation solve still runs, or for a direction the analysis
  /// does not cover or whose Q is empty; else it starts the preparation solve on a worker thread.
  CommandOutcome start(const solver::ApproachDirection& direction, double now_s);
  CommandOutcome abort(double now_s);
  CommandOutcome reset(double now_s);
  CommandOutcome shutdown(double now_s);

  /// The control thread: exactly one caller, once per tick. Never throws; allocation-free after
  /// the first tick of a run; takes only locks held for copies. Writes a valid setpoint into *out
  /// once started (a hold when nothing else), and none before the first START.
  TickResult tick(double now_s, Setpoint* out);

  /// Thread-safe.
  StatusSnapshot status() const;
  /// The preparation solve started by the last START is still running (thread-safe). A simulator
  /// in simulated time waits for it to keep its runs deterministic; a service does not.
  bool preparation_solving() const;
  /// A re-plan is being solved on the re-plan worker (thread-safe); a simulator in simulated time
  /// may wait for it, as for preparation_solving().
  bool replan_solving() const;
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// The analysis the controller runs on (acceleration-aware, see the class comment).
  const Analysis& analysis() const { return analysis_; }
  const solver::OnlineStep& online_step() const { return step_; }
  const ControllerOptions& options() const { return options_; }

 private:
  struct RunSetup;        // what START hands to the tick
  struct PendingSample;   // an accepted vehicle state waiting for the tick
  struct Preparation;     // the worker's result
  struct ReplanRequest;   // what the tick asks the re-plan worker for
  struct Replan;          // the re-plan worker's result
  enum class FallbackStage { kHolding, kRetreating };
  // How often one navigation source's samples arrive, and how late: measured from their stamps.
  struct SourceRate {
    std::array<char, 32> name{};
    double last_stamp_s = 0.0;
    double period_s = 0.0;   // running mean of stamp differences
    double latency_s = 0.0;  // running mean of receive − stamp
    int count = 0;
  };
  static constexpr int kMaxRateSources = 8;
  void blend_estimate(double now_s);
  void filter_prediction(double dt);
  void stale_detail(double state_age_s, int timeout_source);
  double state_timeout(double now_s, int* source) const;

  CommandOutcome command(PhaseEvent event, double now_s);
  CommandOutcome refuse(std::string message);
  void run_preparation(std::uint64_t run, solver::JointVector q_start,
                       solver::JointVector q_nominal);
  TickResult tick_impl(double now_s, Setpoint* out);
  void enter_phase(Phase phase, double now_s);
  void drain_inputs();
  // The condition each phase's tick detected, if any.
  std::optional<PhaseEvent> tick_preparation(double now_s, double dt);
  std::optional<PhaseEvent> tick_servoing(Phase phase, double now_s, double dt);
  std::optional<PhaseEvent> judge_vehicle(double now_s);
  std::optional<PhaseEvent> update_target(Phase phase, const solver::ApproachPath& path, double now_s,
                                          double dt);
  int nearest_analysed_pose(const solver::ApproachPath& path) const;
  double time_to(const solver::JointVector& q) const;
  std::optional<PhaseEvent> judge_tracking(Phase phase, const solver::ApproachPath& path,
                                           double now_s, double dt);
  void tick_fallback(double dt, bool joints_stale);
  void step_toward(const solver::JointVector& q, const solver::JointVector& qd, double dt);
  void hold(double dt);
  void apply_event(std::optional<PhaseEvent> event, std::uint64_t command_epoch_seen);
  template <typename... Args>
  void set_detail(fmt::format_string<Args...> pattern, Args&&... args);
  void publish_status();
  void replan_worker();
  void maybe_request_replan(double now_s, const char* why);
  void pick_up_replan(double now_s);
  bool track_replan(double now_s, double dt);
  template <typename... Args>
  void drop_replan(fmt::format_string<Args...> pattern, Args&&... args);

  const solver::KinematicChain& chain_;
  const solver::ClearanceModel* clearance_;
  ControllerOptions options_;
  Analysis analysis_;
  PlanLookup lookup_;
  solver::DockingPoseSolver poses_;
  solver::MotionLimits limits_;
  solver::OnlineStep step_;
  std::vector<std::string> joint_names_;
  Eigen::Vector3d p_DR_;
  double dt_nominal_;
  double tracking_bound_m_;

  // Listener side: the intake, and the hand-off of accepted samples and joint states.
  mutable std::mutex intake_mutex_;
  StateIntake intake_;
  std::string last_rejection_;
  mutable std::mutex handoff_mutex_;
  std::unique_ptr<PendingSample[]> pending_;
  int pending_count_ = 0;
  std::uint64_t pending_dropped_ = 0;
  double newest_state_stamp_ = -1e300;
  JointStateSample joint_state_;
  bool has_joint_state_ = false;
  std::array<SourceRate, kMaxRateSources> rates_{};  // per navigation source, measured
  int rate_count_ = 0;
  solver::JointVector shared_commanded_q_;
  bool shared_started_ = false;

  // Commands: the authoritative phase and what START hands to the tick.
  mutable std::mutex command_mutex_;
  Phase phase_ = Phase::kIdle;
  const char* reason_ = "";
  std::array<char, 256> detail_{};
  std::uint64_t changes_ = 0;
  std::uint64_t command_epoch_ = 0;
  std::unique_ptr<RunSetup> setup_;

  // The preparation worker.
  std::mutex worker_mutex_;
  std::thread worker_;
  std::atomic<bool> worker_busy_{false};
  // The worker publishes its result into published_; the tick swaps it with its own
  // preparation_ (pointer moves under preparation_mutex_, nothing else) when it belongs to the
  // tick's run; the worker frees what comes back (retired_) on its next result or at destruction.
  std::mutex preparation_mutex_;
  std::unique_ptr<Preparation> published_;
  std::unique_ptr<Preparation> retired_;

  // The re-plan worker: one thread for the controller's life, owning its InterceptionPlanner
  // (Ipopt objects are per thread; the solver serialises the solves themselves on the project's
  // Ipopt mutex). The tick writes *replan_request_ under replan_request_mutex_ (a copy of fixed-
  // size vectors) and notifies; the worker copies it out and solves without the lock. Results go
  // back as the preparation's do: replan_published_ is swapped with the tick's replan_, the worker
  // frees what comes back.
  std::thread replan_thread_;
  std::mutex replan_request_mutex_;
  std::condition_variable replan_cv_;
  std::unique_ptr<ReplanRequest> replan_request_;
  bool replan_request_pending_ = false;
  bool replan_stop_ = false;
  std::atomic<bool> replan_busy_{false};
  std::mutex replan_result_mutex_;
  std::unique_ptr<Replan> replan_published_;
  std::unique_ptr<Replan> replan_retired_;

  // Tick thread only.
  std::unique_ptr<RunSetup> run_;
  std::uint64_t seen_epoch_ = 0;
  Phase tick_phase_ = Phase::kIdle;
  bool started_ = false;
  std::uint64_t seq_ = 0;
  double last_now_ = 0.0;
  solver::JointVector cmd_q_, cmd_qd_, cmd_qdd_;
  solver::OnlineOutput step_out_;
  solver::OnlineResult last_step_ = solver::OnlineResult::kWorking;
  VehicleEstimator estimator_;
  std::unique_ptr<PendingSample[]> drained_;
  int drained_count_ = 0;
  JointStateSample joint_copy_;
  bool joint_copy_valid_ = false;
  // run state
  std::unique_ptr<Preparation> preparation_;  // the plan the tick samples (tick-owned)
  bool preparation_picked_ = false;
  double preparation_t0_ = 0.0;
  double phase_t0_ = 0.0;
  solver::JointVector target_q_, target_qd_;
  solver::JointVector velocity_limits_;
  double target_s_ = 0.0;
  int ik_failures_ = 0;
  double capture_held_s_ = 0.0;
  FallbackStage fallback_stage_ = FallbackStage::kHolding;
  PathPrediction prediction_;
  double tracking_error_m_ = 0.0;
  bool tracking_ = false;
  std::array<char, 256> pending_detail_{};  // the numbers behind this tick's event
  // Innovation blending (ControllerOptions::innovation_blend_s).
  std::uint64_t seen_updates_ = 0;
  bool smoothed_valid_ = false;
  double smoothed_t_ = 0.0;
  Eigen::Vector3d smoothed_p_ = Eigen::Vector3d::Zero(), smoothed_v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d blend_p_ = Eigen::Vector3d::Zero(), blend_v_ = Eigen::Vector3d::Zero();
  double blend_t0_ = 0.0, blend_s_ = 0.0;
  Eigen::Vector3d estimator_velocity_ = Eigen::Vector3d::Zero();  // unblended, for the check
  // The prediction filter (ControllerOptions::prediction_filter_s).
  bool filtered_valid_ = false;
  double filtered_u_ = 0.0, filtered_v_ = 0.0;
  std::uint64_t filtered_restarts_ = 0;
  int updated_source_ = -1;  // source slot of the newest sample the filter took this tick
  std::array<SourceRate, kMaxRateSources> tick_rates_{};  // copied from rates_ at each drain
  int tick_rate_count_ = 0;
  // re-plans
  std::unique_ptr<Replan> replan_;  // the plan the tick tracks (tick-owned)
  bool replan_active_ = false;
  solver::JointVector replan_q_;  // the active plan's positions this tick
  std::uint64_t replan_awaited_ = 0;  // id of the request in flight (0: none)
  std::uint64_t replan_next_id_ = 0;
  double replan_requested_at_ = -1e300;
  std::uint64_t seen_restarts_ = 0;
  double grace_t0_ = 0.0;  // the tracking-error grace runs from here (SERVOING, or a jump)
  // After a jump of the IK target the arm is judged only once it can have reached the new target
  // at its limits (plus kReachMargin_s for the online step's approach to rest).
  static constexpr double kReachMargin_s = 0.5;
  double reach_until_s_ = -1e300;
  solver::JointVector analysed_seed_;  // the third IK start (no allocation in the tick)
  std::uint64_t replans_requested_ = 0, replans_ = 0, replans_dropped_ = 0;
  std::array<char, 160> replan_drop_{};
  const char* replan_cause_ = "";  // a string literal
  std::uint64_t phase_entries_ = 0;  // a re-plan belongs to the phase entry that requested it
  VehicleEstimate estimate_;    // this tick's estimate, extrapolated to now
  double state_timeout_now_s_ = 0.0;  // the vehicle-state timeout the latest tick applied

  // Status for status(): written by the tick under status_mutex_.
  mutable std::mutex status_mutex_;
  StatusSnapshot status_numbers_;
  std::array<char, 160> status_replan_drop_{};
  const char* status_replan_cause_ = "";
};

}  // namespace dockplan::planner::docking
