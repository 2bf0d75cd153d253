#pragma once
// One tick of the whole arm, pure and clock-free: the one tick that jointd's loop
// (loop/control_loop.hpp: adds the timer, the bus and the rings) and the offline simulator
// (sim/simulator.hpp: adds the plant) both run. Each tick k:
//
//   requests (offered plan, stop, estop, stop signal) + the feedback the bus read
//   → every joint's control step (control/control_step.hpp) on the desired sample
//   → faults, worst first → the reaction → what to send: torques, then perhaps a halt
//   → the telemetry sample, the events, the tick's statistics.
//
// What the arm is doing is one ArmMode, moved on only by next_transition(), whose rows are the
// table in arm_tick.cpp (tests/unit/loop/arm_tick_test.cpp checks each):
//
//   halted ──run_started──► tracking;  halted ──resumed──► ramp_in ──ramp_done──► tracking
//   tracking|holding ──plan_taken──► tracking
//   tracking|decelerating|holding ──stop_asked──► decelerating ──decelerated──► holding
//   ramp_in|tracking ──table_ended──► controlled_stop | halted (LoopSetup::on_complete; hold: stays)
//   any moving mode ──fault──► controlled_stop (its reaction is controlled_stop) | halted
//   controlled_stop ──stop_outside──► halted (quick stop);  ──at_rest──► halted (disable)
//
// Faults (safety/fault.hpp, docs/faults.md) are detected in the tick and reacted to in the same
// tick: a drive fault at once; late feedback, failed sends or bus errors after max_bad_io_ticks
// consecutive ticks (the bus's own IoFault says which); limits and non-finite commands at once
// (control/joint_limits.hpp); frozen feedback after faults.stale_feedback_ticks; the overrun
// policy's verdict; then an emergency stop, then a stop signal. A reaction that halts replaces
// this tick's torques; the end of a controlled stop (disable) and of a trajectory that completes
// with a quick stop follow this tick's torques.
//
// A controlled stop: from the next tick on every joint tracks a deceleration to rest
// (loop/stop_profile.hpp) planned from this tick's state — the measured one after a following
// error or a limit, the desired one otherwise — at least faults.controlled_stop_s long, longer if
// the torque limit needs it, shorter if it would come to rest beyond a soft limit; then holds the
// rest position until every |θ̇| ≤ 0.01 rad/s and |θ − θ_rest| ≤ 10 mrad for 0.1 s (waiting at
// most 2 s for that), then disables — or, with faults.after_controlled_stop hold, holds on until a
// stop signal. A joint that cannot come to rest inside its soft limits escalates it to a quick
// stop (event stop_escalated). A stop request (stop_motion) is the same deceleration from the
// desired state, held at rest without end (mode holding). The stops' desired samples and their
// feedforward come from one place, stop_sample().
//
// The ramp-in after resume(): the torque rises from 0 to the controller's over
// faults.controlled_stop_s (whatever the mode meanwhile); requests wait until it is done.
//
// Service mode (LoopSetup::service): the end of a trajectory is not the end; offered plans queue
// (loop/plan_handoff.hpp) and the next starts in the tick after the one that tracked the last
// sample of the plan before it (or, after a stop request, once at rest).
//
// After construction every method but resume() and offer() is noexcept, allocation-free and
// bounded in time (real-time safe). Not thread-safe, except offer() (one other thread).

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/arm_predictor.hpp"
#include "control/control_step.hpp"
#include "control/controller.hpp"
#include "control/joint_limits.hpp"
#include "hal/joint_bus.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/plan_errors.hpp"
#include "loop/plan_handoff.hpp"
#include "loop/stop_profile.hpp"
#include "loop/telemetry.hpp"
#include "safety/exit_code.hpp"
#include "safety/fault.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// One joint as the tick runs it.
struct LoopJoint {
  TrajectoryTable table;
  Controller controller;
  JointLimits limits;
  PendulumParams model;  ///< the controller's model without an arm: the stops' feedforward and allowed deceleration,
                         ///< the predictor's
  /// Learning's correction table for `table` (null: none); dropped by resume(), whose tables differ.
  std::shared_ptr<const IterativeLearning> learning{};
};

/// Trajectories to follow from the next tick on, one table per joint, each starting at the
/// joint's current θ_d (service mode: a move, or a hold). Built off the RT thread.
struct LoopPlan {
  std::uint64_t id = 0;  ///< > 0, the requester's; shown in telemetry
  std::vector<TrajectoryTable> tables;
  /// One correction table per joint for `tables` (empty, or a null entry: none).
  std::vector<std::shared_ptr<const IterativeLearning>> learning{};
  /// Null, or where the loop records each joint's error at each sample of `tables` it tracks
  /// (loop/plan_errors.hpp), for whoever learns from the run.
  std::shared_ptr<PlanErrors> errors{};
};

struct LoopSetup {
  std::chrono::nanoseconds period{1'000'000};
  std::chrono::nanoseconds spin{0};             ///< the timer's spin tail before each deadline (PeriodicTimer); 0: off
  std::chrono::nanoseconds feedback_budget{0};  ///< how long read() may wait after the wake-up
  std::size_t hold_ticks = 0;                   ///< after the longest table, hold its end this long
  OverrunLimits overrun;
  std::uint32_t max_bad_io_ticks = 3;  ///< consecutive not-ok ticks that are a fault; 0: never
  FaultSettings faults;
  bool service = false;          ///< hold the end of a trajectory and wait for plans, instead of completing
  std::size_t queued_plans = 1;  ///< service: plans offer() may queue ahead of the one followed (≥ 1)
  /// As the tables were built: the stops' samples follow it, and the feedback acts on the whole
  /// arm's state predicted over its delay (control/arm_predictor.hpp).
  HoldCompensation compensation;
  /// Not service: what the end of the trajectory does. jointd's config defaults to hold
  /// (config/daemon_config.hpp).
  OnComplete on_complete = OnComplete::quick_stop;
  /// Every joint's feedforward adapts (settings.enabled), from the joint's model; reset by resume().
  StepAdaptation adaptation{};
  /// The arm's model (the config's `arm:`): a stop's feedforward is the whole arm's inverse
  /// dynamics (arm_stop_feedforward), and the compensation's predictor integrates it; null: each
  /// joint's own model (StopProfile::sample(), a PendulumArm of LoopJoint::model).
  std::shared_ptr<const ArmDynamics> arm{};
};

/// A fault as the tick detected it.
struct DetectedFault {
  FaultKind kind = FaultKind::stop_requested;
  std::uint32_t joint = 0;
  std::uint64_t tick = 0;  ///< the tick count at detection (ticks since the first run)
  FaultReaction reaction = FaultReaction::quick_stop;
  friend bool operator==(const DetectedFault&, const DetectedFault&) = default;
};

/// How one run ended: the trajectory completed, or a fault (a stop request included) stopped it.
struct LoopOutcome {
  std::optional<DetectedFault> fault;
  bool completed() const noexcept { return !fault; }
  ExitCode exit_code() const noexcept { return fault ? jointd::exit_code(fault->kind) : kExitOk; }
};

/// "completed", or the fault and its reaction ("following_error on joint 0 at tick 812: controlled_stop").
std::string describe(const LoopOutcome& outcome, const std::vector<std::string>& joint_names);

/// What the arm is doing: the tick's mode (its transitions: the table in arm_tick.cpp).
enum class ArmMode : std::uint8_t {
  ramp_in,          ///< tracking while the torque ramps in after resume(); requests wait
  tracking,         ///< a table: the trajectory, a plan, or the hold at its end
  decelerating,     ///< a stop request's deceleration to rest
  holding,          ///< a stop request's rest position, held
  controlled_stop,  ///< a fault's (or the completion's) deceleration to rest, then held until it ends
  halted,           ///< the drives were halted: no tick runs
};

/// ramp_in or tracking: a table is followed (the trajectory, a plan, or the hold at its end).
constexpr bool follows_table(ArmMode mode) noexcept { return mode == ArmMode::ramp_in || mode == ArmMode::tracking; }

struct SnapshotJoint {
  double desired_rad = 0.0;     ///< θ_d at this tick
  double position_rad = 0.0;    ///< measured
  double velocity_rad_s = 0.0;  ///< measured
  double torque_nm = 0.0;       ///< the last torque sent (0 once halted)
};

/// The loop's state after one tick, published whole (ControlLoop::snapshot()).
struct LoopSnapshot {
  std::uint64_t cycles = 0;  ///< ticks run so far (all runs)
  std::uint64_t overruns = 0;
  std::uint64_t missed_periods = 0;
  std::uint64_t plan_id = 0;       ///< the plan or stop being followed (0: the configured trajectory)
  std::uint64_t plan_sample = 0;   ///< its sample (a stop: ticks since it began)
  std::uint64_t plan_samples = 0;  ///< its length (a stop: its deceleration's ticks)
  ArmMode mode = ArmMode::halted;  ///< halted also while the loop does not tick
  std::uint8_t fault = 0;          ///< the run's FaultKind, encode_optional()'s byte (loop/telemetry.hpp)
  std::uint32_t fault_joint = 0;
  std::uint64_t fault_tick = 0;  ///< the tick the run's fault was detected at (DetectedFault::tick)
  std::uint32_t joint_count = 0;
  std::array<SnapshotJoint, kMaxJoints> joints{};
  /// Each joint's drive as of the tick's read (hal::JointBus::drive_states, filled in by the loop;
  /// zero: no drive).
  std::array<hal::DriveState, kMaxJoints> drives{};
};

/// One tick's contribution to the loop's statistics (loop/stats_drain.hpp). The tick fills what it
/// knows (tracking, saturation, overruns); the loop adds timing, I/O and drops.
struct LoopTickRecord {
  std::int64_t wake_latency_ns = 0;
  std::int64_t compute_ns = 0;
  std::int64_t missed_periods = 0;
  long minor_faults = 0;
  std::uint32_t saturated = 0;  ///< joint-ticks
  std::uint32_t telemetry_dropped = 0;
  std::uint32_t events_dropped = 0;
  std::uint32_t unrecorded = 0;  ///< earlier ticks lost on a full ring
  std::uint32_t tracked = 0;     ///< bit j: error_rad[j] counts
  bool tick = false;             ///< false: only the counts above, not a tick
  bool overran = false;
  bool io_problem = false;
  std::array<double, kMaxJoints> error_rad{};
};

// The state machine (ArmMode: above).

enum class ArmEvent : std::uint8_t {
  run_started,   ///< run() begins
  resumed,       ///< resume(): new tables, the torque ramps in from zero
  ramp_done,     ///< the ramp-in reached the full torque
  plan_taken,    ///< an offered plan starts this tick
  stop_asked,    ///< a new stop request (stop_motion)
  decelerated,   ///< a stop request's deceleration is over
  table_ended,   ///< the trajectory and its hold_ticks are over (not service)
  fault,         ///< a fault was detected this tick
  stop_outside,  ///< the controlled stop just planned cannot come to rest inside the soft limits
  at_rest,       ///< the controlled stop is over (at rest long enough, or waited too long)
};

enum class ArmAction : std::uint8_t {
  none,
  start_plan,             ///< follow the plan just taken from its first sample
  plan_stop,              ///< decelerate from the desired state (a stop request)
  begin_controlled_stop,  ///< decelerate from this tick's state, then hold (may escalate: stop_outside)
  halt_reaction,          ///< halt the drives with the fault's reaction (quick stop or disable)
  halt_quick_stop,        ///< halt the drives with a quick stop
  halt_disable,           ///< halt the drives with a disable
};

/// A row's condition on the context. The guards of one (mode, event) are mutually exclusive.
enum class ArmGuard : std::uint8_t {
  always,
  complete_with_stop,        ///< on_complete controlled_stop
  complete_with_quick_stop,  ///< on_complete quick_stop
  reaction_controlled_stop,  ///< the fault's reaction is controlled_stop
  reaction_halts,            ///< the fault's reaction is quick_stop or disable
};

/// What a transition may depend on besides the mode and the event.
struct ArmContext {
  OnComplete on_complete = OnComplete::quick_stop;
  FaultReaction reaction = FaultReaction::quick_stop;  ///< fault: its configured reaction
};

struct ArmRow {
  ArmMode mode;
  ArmEvent event;
  ArmGuard guard;
  ArmMode next;
  ArmAction action;
};

struct ArmTransition {
  ArmMode next;
  ArmAction action;
  friend bool operator==(const ArmTransition&, const ArmTransition&) = default;
};

/// The transition table, one row per (mode, event, guard).
std::span<const ArmRow> arm_table() noexcept;
bool holds(ArmGuard guard, const ArmContext& context) noexcept;
/// The row for mode and event whose guard holds; without one, nothing changes: {mode, none}.
ArmTransition next_transition(ArmMode mode, ArmEvent event, const ArmContext& context) noexcept;
std::string_view to_string(ArmMode mode) noexcept;

/// What the bus and the outside asked for, for one tick.
struct ArmTickInput {
  hal::IoStatus read_status = hal::IoStatus::ok;        ///< this tick's read
  hal::IoStatus last_write_status = hal::IoStatus::ok;  ///< the last tick's write (a failed send shows after it)
  hal::IoFault io_fault{};                              ///< the bus's io_fault() when either status is not ok
  bool overran = false;                                 ///< the timer woke this tick more than a period late
  std::int64_t missed_periods = 0;
  std::uint64_t stop_id = 0;    ///< the last stop request's id (a new one: stop_asked)
  bool emergency_stop = false;  ///< an estop arrived (kept until taken)
  bool stop_signal = false;     ///< SIGTERM/SIGINT: the fault stop_requested; ends a held controlled stop
};

/// What one tick decided.
struct ArmTickOutput {
  static constexpr std::size_t kMaxEvents = 8;
  bool write = true;                   ///< send torque_nm
  std::optional<hal::DriveStop> halt;  ///< then (or, without write, instead) halt the drives
  bool end = false;                    ///< the run is over after this tick (halted)
  JointArray<double> torque_nm;
  /// Complete but for wake_latency_ns, compute_ns and status (the loop's).
  TelemetrySample sample{};
  LoopTickRecord record{};  ///< tracking, saturation and overruns of this tick
  std::array<LoopEvent, kMaxEvents> events{};
  std::size_t event_count = 0;
  std::uint32_t events_dropped = 0;  ///< beyond kMaxEvents (not expected)
};

class ArmTick {
 public:
  /// Start-up (allocates; throws std::invalid_argument on bad overrun limits). One LoopJoint per
  /// joint, at most kMaxJoints.
  ArmTick(std::vector<LoopJoint> joints, const LoopSetup& setup);

  /// The feedback the bus reads into before each tick (the loop), or the plant's (the simulator).
  JointArray<hal::JointFeedback>& feedback() noexcept { return feedback_; }
  const JointArray<hal::JointFeedback>& feedback() const noexcept { return feedback_; }

  /// A run begins (run()): fault and bus counters cleared; halted → tracking.
  void start_run() noexcept;
  /// One tick (see the header comment).
  const ArmTickOutput& tick(const ArmTickInput& in) noexcept;

  /// Not real-time, halted: the next run tracks `tables` (starting at the measured position) from
  /// their first sample, the torque ramping in from zero; stop requests up to stop_id are old.
  void resume(std::vector<TrajectoryTable> tables, std::uint64_t stop_id);
  /// Not real-time, one other thread: queues a plan (PlanHandoff::offer).
  bool offer(std::unique_ptr<LoopPlan>& plan) { return plans_.offer(plan); }

  ArmMode mode() const noexcept { return mode_; }
  /// The state after the last tick; `running` false: as halted (the loop is not ticking).
  LoopSnapshot snapshot(bool running) const noexcept;
  const std::optional<DetectedFault>& fault() const noexcept { return fault_; }
  std::uint64_t ticks() const noexcept { return tick_; }
  std::size_t joint_count() const noexcept { return joints_.size(); }
  const LoopJoint& joint(std::size_t j) const noexcept { return joints_[j]; }
  const ControlStep& step(std::size_t j) const noexcept { return steps_[j]; }
  /// The sample of each joint's table where the last run stopped following it.
  std::size_t last_sample() const noexcept { return sample_; }

 private:
  /// Runs the table for `event` and performs its action; kind: the fault or stop it is about.
  ArmTransition on(ArmEvent event, FaultKind kind = FaultKind::stop_requested,
                   FaultReaction reaction = FaultReaction::quick_stop) noexcept;
  void halt(hal::DriveStop stop) noexcept;
  bool takes_requests() const noexcept;
  void take_offer() noexcept;
  void take_stop_request(std::uint64_t id) noexcept;
  /// The desired sample of joint j at this tick (a table's, or the stop's).
  TrajectorySample desired(std::size_t j) const noexcept;
  /// The stops' and holds' desired sample k of joint j, with its feedforward: the one place the
  /// model's torque of a stop and of the rest it holds comes from.
  TrajectorySample stop_sample(std::size_t j, std::size_t k) const noexcept;
  /// Plans every joint's stop to rest from its desired or measured state; the first joint that
  /// cannot come to rest inside its soft limits.
  std::optional<std::uint32_t> plan_stops(bool from_measured) noexcept;
  /// After a tick of a controlled stop: true when it ends now.
  bool stop_over(bool stop_signal) const noexcept;
  void step_joints(double ramp_scale) noexcept;
  std::optional<FaultKind> detect(const ArmTickInput& in, std::uint32_t& joint) noexcept;
  void react(FaultKind kind, std::uint32_t joint) noexcept;
  void report(LoopEventKind kind, std::int64_t value, std::uint32_t joint = 0) noexcept;
  const TrajectoryTable& table(std::size_t joint) const noexcept {
    return plans_.active() ? plans_.active()->tables[joint] : joints_[joint].table;
  }
  const IterativeLearning* learning(std::size_t joint) const noexcept;
  std::size_t plan_length() const noexcept;
  std::size_t run_samples() const noexcept;

  std::vector<LoopJoint> joints_;
  std::vector<ControlStep> steps_;
  PlanHandoff<LoopPlan> plans_;  // active() null: the joints' own tables
  LoopSetup setup_;
  double period_s_;
  std::uint32_t ramp_ticks_;
  std::uint32_t rest_hold_ticks_;  // a controlled stop holds the joints at rest this long
  std::size_t max_settle_ticks_;   // ... but waits at most this long for them to be at rest
  OverrunPolicy overrun_policy_;

  ArmMode mode_ = ArmMode::halted;
  ArmTickOutput out_;
  bool after_write_ = false;  // this tick's torques are decided: a halt now follows them
  std::uint64_t tick_ = 0;    // ticks since the first run
  std::size_t sample_ = 0;    // index into the tables
  std::uint32_t ramp_tick_ = 0;
  bool ramping_ = false;
  std::optional<DetectedFault> fault_;
  JointArray<hal::JointFeedback> feedback_;
  JointArray<hal::JointFeedback> previous_feedback_;
  JointArray<std::uint32_t> stale_ticks_;
  std::uint32_t bad_io_ticks_ = 0;  // consecutive
  bool estop_pending_ = false;
  std::uint64_t overruns_ = 0;
  std::uint64_t missed_periods_ = 0;
  // The stops: a stop request's, or a controlled stop's.
  std::uint64_t stop_seen_ = 0;   // the last request taken
  std::uint64_t stop_id_ = 0;     // the request being followed (0: a controlled stop's)
  bool on_stop_profile_ = false;  // the desired trajectory is stop_, not a table
  std::size_t stop_tick_ = 0;
  std::size_t stop_ticks_ = 0;    // the longest joint's deceleration
  std::uint32_t rest_ticks_ = 0;  // a controlled stop's consecutive ticks at rest
  JointArray<StopProfile> stop_;
  std::unique_ptr<ArmDynamics> arm_;       // setup.arm's clone, this tick's own; null: none
  ArmPredictor predictor_;                 // the state at t_{k+d} the feedback acts on (compensation)
  JointArray<JointState> measured_;        // this tick's measured states, for the predictor
  JointArray<JointState> fed_back_;        // ... and what the feedback acts on
  mutable JointArray<double> stop_ff_nm_;  // the arm's stop feedforward at stop tick stop_ff_tick_
  mutable std::size_t stop_ff_tick_ = 0;
  mutable bool stop_ff_valid_ = false;
};

}  // namespace jointd
