#pragma once
// The real-time control loop. Each tick k:
//   wait for the deadline → bus.read(feedback) → u_j = step_j(table_j[k], feedback_j)
//   → faults? → bus.write(u) or bus.halt() → metrics, telemetry, heartbeat.
// step_j is the joint's control step (control/control_step.hpp: controller → adaptation or
// learning hook → limits), the same the offline simulator runs; the torque ramp-in after resume()
// stays the loop's, around it.
//
// Faults (safety/fault.hpp, docs/faults.md) are detected in the tick and reacted to in the same
// tick, through one place (react()): the configured reaction of the fault table is
//   quick_stop / disable  bus.halt(...) instead of this tick's write; the loop ends;
//   controlled_stop       from the next tick on every joint tracks, with its controller's
//                         feedforward and feedback and its limits, a deceleration to rest
//                         (loop/stop_profile.hpp, as stop_motion()'s) planned from this tick's
//                         state — the measured one after a following error or a limit, the
//                         desired one otherwise — at least faults.controlled_stop_s long, longer
//                         if the torque limit needs it, shorter if it would come to rest beyond a
//                         soft limit; then holds the rest position (gravity torque) until every
//                         |θ̇| ≤ 0.01 rad/s and |θ − θ_rest| ≤ 10 mrad for 0.1 s (waiting at most
//                         2 s for that), then bus.halt(disable) — or,
//                         with faults.after_controlled_stop hold, holds on until a stop request.
//                         A joint that cannot come to rest inside its soft limits at the allowed
//                         deceleration escalates it to quick_stop (event stop_escalated).
// A fault detected during a controlled stop that cannot be ridden out that way (the bus or the
// drive failing) halts at once with its own reaction. A stop request (SIGTERM) is the fault
// stop_requested. The end of the trajectory (and of its hold_ticks) is LoopSetup::on_complete:
// hold (the loop goes on at the last sample until a stop request or a fault), a controlled stop
// as above that is not a fault (the run completed), or a quick stop.
// Detection: a drive fault at once; late feedback, failed sends or bus errors after
// max_bad_io_ticks consecutive ticks; limits at once (control/joint_limits.hpp); stale feedback
// after faults.stale_feedback_ticks; overruns through the overrun policy.
//
// The trajectory advances one sample per executed tick: when an overrun skips periods, the move
// is delayed by them rather than jumping θ_d (and the torque) forward.
//
// In service mode (LoopSetup::service) the end of a trajectory is not the end: the loop holds its
// last sample until offer() hands it a new plan. Offered plans queue (LoopSetup::queued_plans);
// the loop takes the next in the tick after the one that followed the last sample of the plan
// before it (or, after stop_motion(), once at rest): queued moves follow each other without a gap
// (loop/plan_handoff.hpp: the old plan is freed by a later offer, never on the RT thread).
// stop_motion() asks the loop to bring the desired trajectory to rest from where it is at the
// tick that takes the request — θ_d, θ̇_d and θ̈_d continue without a step (loop/stop_profile.hpp)
// — and to hold there with the model's static torque.
//
// What the loop is doing is published every tick as one consistent LoopSnapshot (a seqlock,
// loop/seqlock.hpp), and its statistics as one record per tick through a ring that whoever
// holds the statistics drains (stats_ring_): readers on other threads never see a half-written
// tick and never make the RT thread wait (it skips draining while a reader holds them).
//
// run() is the RT thread's body: noexcept, and after construction nothing in it allocates,
// locks, logs or makes a system call other than the clock, the sleep and the bus's own I/O.
// offer(), stop_motion(), emergency_stop(), snapshot() and read_stats() may be called from other
// threads while it runs (offer() from one thread only); resume() and monitor() (not real-time)
// only while run() is not running.

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <stop_token>
#include <string_view>
#include <utility>
#include <vector>

#include "control/control_step.hpp"
#include "control/controller.hpp"
#include "control/joint_limits.hpp"
#include "control/tracking_metrics.hpp"
#include "hal/joint_bus.hpp"
#include "loop/latency_stats.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/periodic_timer.hpp"
#include "loop/plan_errors.hpp"
#include "loop/plan_handoff.hpp"
#include "loop/seqlock.hpp"
#include "loop/spsc_ring.hpp"
#include "loop/stop_profile.hpp"
#include "loop/telemetry.hpp"
#include "loop/watchdog_supervisor.hpp"
#include "safety/exit_code.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// One joint as the loop runs it.
struct LoopJoint {
  TrajectoryTable table;
  Controller controller;
  JointLimits limits;
  PendulumParams model;  ///< the controller's model: the stops' feedforward and allowed deceleration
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
  std::chrono::nanoseconds spin{0};  ///< the timer's spin tail before each deadline (PeriodicTimer); 0: off
  std::chrono::nanoseconds feedback_budget{0};  ///< how long read() may wait after the wake-up
  std::size_t hold_ticks = 0;                   ///< after the longest table, hold its end this long
  OverrunLimits overrun;
  std::uint32_t max_bad_io_ticks = 3;  ///< consecutive not-ok ticks that are a fault; 0: never
  FaultSettings faults;
  bool service = false;  ///< hold the end of a trajectory and wait for plans, instead of completing
  std::size_t queued_plans = 1;  ///< service: plans offer() may queue ahead of the one followed (≥ 1)
  HoldCompensation compensation;  ///< as the tables were built: stop_motion()'s samples follow it
  /// Not service: what the end of the trajectory does. jointd's config defaults to hold
  /// (config/daemon_config.hpp); quick_stop here is what the loop did before it was a choice.
  OnComplete on_complete = OnComplete::quick_stop;
  /// Every joint's feedforward adapts (settings.enabled), from the joint's model; reset by resume().
  StepAdaptation adaptation{};
};

/// A fault as the loop detected it.
struct DetectedFault {
  FaultKind kind = FaultKind::stop_requested;
  std::uint32_t joint = 0;
  std::uint64_t tick = 0;  ///< the loop's tick count at detection (ticks since the first run)
  FaultReaction reaction = FaultReaction::quick_stop;
};

/// How one run() ended: the trajectory completed, or a fault (a stop request included) stopped it.
struct LoopOutcome {
  std::optional<DetectedFault> fault;
  bool completed() const noexcept { return !fault; }
  ExitCode exit_code() const noexcept { return fault ? jointd::exit_code(fault->kind) : kExitOk; }
};

/// "completed", or the fault and its reaction ("following_error on joint 0 at tick 812: controlled_stop").
std::string describe(const LoopOutcome& outcome, const std::vector<std::string>& joint_names);

/// Counters and distributions of a run; complete once run() has returned.
struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;         ///< ticks that overran
  std::uint64_t missed_periods = 0;   ///< periods skipped by those overruns
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t io_problem_ticks = 0;  ///< ticks whose read or write was not ok
  std::uint64_t saturated_ticks = 0;   ///< joint-ticks whose torque was saturated or rate limited (StepOutput::saturated)
  long minor_faults_in_loop = 0;       ///< getrusage(RUSAGE_THREAD) delta over the loop
  // Ranges: 20 ms of wake-up latency in 1 µs bins; 20 ms of tick time in 100 ns bins (on CAN the
  // tick includes the wait for the drives' feedback). Beyond, only the exact maximum is kept.
  LatencyStats wake_latency{std::chrono::microseconds{1}, 20'000};
  LatencyStats compute{std::chrono::nanoseconds{100}, 200'000};
  std::vector<TrackingMetrics> tracking;  ///< per joint, over the ticks that tracked a trajectory
  std::vector<double> theta_max_rad;      ///< per joint, for the percent error
  /// Ticks missing from all of the above because a reader held the statistics for longer than
  /// the ring of pending ticks lasts (4096 ticks); 0 unless a reader stalled.
  std::uint64_t ticks_unrecorded = 0;
};

/// What the loop is doing (LoopSnapshot::motion).
enum class LoopMotion : std::uint8_t {
  following,        ///< a table: the configured trajectory or a plan, the hold at its end included
  decelerating,     ///< stop_motion(): the desired trajectory is coming to rest
  stopped,          ///< stop_motion(): the desired trajectory is at rest, held there
  controlled_stop,  ///< a fault's controlled stop: decelerating to rest, or held there
  halted,           ///< the loop does not tick: the drives were halted (or it has not started)
};

std::string_view to_string(LoopMotion motion) noexcept;

struct SnapshotJoint {
  double desired_rad = 0.0;     ///< θ_d at this tick
  double position_rad = 0.0;    ///< measured
  double velocity_rad_s = 0.0;  ///< measured
  double torque_nm = 0.0;       ///< the last torque sent (0 once halted)
};

/// The loop's state after one tick, published whole (ControlLoop::snapshot()).
struct LoopSnapshot {
  std::uint64_t cycles = 0;          ///< ticks run so far (all runs)
  std::uint64_t overruns = 0;
  std::uint64_t missed_periods = 0;
  std::uint64_t plan_id = 0;         ///< the plan or stop being followed (0: the configured trajectory)
  std::uint64_t plan_sample = 0;     ///< its sample (a stop: ticks since it began)
  std::uint64_t plan_samples = 0;    ///< its length (a stop: its deceleration's ticks)
  LoopMotion motion = LoopMotion::halted;
  std::uint8_t fault = 0;            ///< 0: none; else 1 + FaultKind of the run's fault
  std::uint32_t fault_joint = 0;
  std::uint64_t fault_tick = 0;      ///< the tick the run's fault was detected at (DetectedFault::tick)
  std::uint32_t joint_count = 0;
  std::array<SnapshotJoint, kMaxJoints> joints{};
};

/// One tick's contribution to LoopStats, as the RT thread hands it over.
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

class ControlLoop {
 public:
  /// Start-up: one LoopJoint per bus joint.
  ControlLoop(hal::JointBus& bus, std::vector<LoopJoint> joints, const LoopSetup& setup,
              SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events, Heartbeat& heartbeat);
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  /// The RT thread's body. Returns when the trajectory is done (the drives halted) or a fault's
  /// reaction has been carried out.
  LoopOutcome run(std::stop_token stop) noexcept;

  /// After a fault, with the drives enabled again and run() not running: the next run() tracks
  /// these tables (which start at the measured position) from their first sample, and the torque
  /// starts from zero, what the re-enabled drives apply, through the ramp of a controlled stop.
  void resume(std::vector<TrajectoryTable> tables);

  /// Queues a plan for the running loop, taken at the tick boundary where the plan before it has
  /// ended (at once when it has), once the torque ramp-in after resume() is over (the old one is
  /// freed here, on the caller's thread, at a later offer). False, and the plan untaken, when
  /// LoopSetup::queued_plans offers are not taken yet. Not real-time; one calling thread.
  bool offer(std::unique_ptr<LoopPlan>& plan) { return plans_.offer(plan); }
  /// At the next tick (after taking an offered plan, if there is one): the desired trajectory of
  /// every joint decelerates from its current θ_d, θ̇_d, θ̈_d to rest (LoopSetup::faults'
  /// controlled_stop_s, longer if the joint's torque limit needs it) and holds there; the snapshot
  /// shows plan_id `id` (> 0, the requester's) and motion decelerating, then stopped. The plans
  /// offered with a smaller id and not taken yet are dropped; a plan offered later starts once at
  /// rest. Any thread; a request with the id of the last one is ignored.
  void stop_motion(std::uint64_t id) noexcept { stop_request_.store(id, std::memory_order_release); }
  /// The fault emergency_stop at the next tick: its reaction (quick stop by default). Any thread.
  void emergency_stop() noexcept { estop_.store(true, std::memory_order_release); }

  /// The state after the last tick, whole. Any thread, wait-free for the loop.
  LoopSnapshot snapshot() const noexcept;
  /// Calls f(const LoopStats&) with the statistics of every tick so far, consistent (all of a
  /// tick or none of it). Any thread, not real-time: it may wait for the loop to finish
  /// accounting one tick (a few hundred ns); the loop never waits for it.
  template <typename F>
  decltype(auto) read_stats(F&& f) const {
    const StatsHold hold(*this);
    return std::forward<F>(f)(std::as_const(stats_));
  }
  /// While run() is not running (halted after a fault): reads the joints' feedback and publishes
  /// it in the snapshot, so that status is not frozen while the drives are off. Not real-time.
  void monitor() noexcept;

  /// The measured state of each joint at the last tick (not real-time: after run() returned).
  std::vector<JointState> last_states() const;
  /// Joint j's adaptive estimator (null: it does not adapt). Not real-time: while run() is not running.
  const AdaptiveFeedforward* adaptive(std::size_t j) const noexcept { return steps_[j].adaptive(); }
  /// The sample of each joint's table where the last run stopped following it.
  std::size_t last_sample() const noexcept { return sample_; }

  /// Ticks run and ticks overrun so far; readable from any thread while the loop runs.
  std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  /// The statistics, for the end-of-run summary: only once run() has returned for good (no
  /// reader may hold them either). Any other time: read_stats().
  const LoopStats& stats() const {
    read_stats([](const LoopStats&) {});  // applies the ticks still pending
    return stats_;
  }

 private:
  enum class Phase : std::uint8_t { tracking, stopping };

  using TickRecord = LoopTickRecord;
  /// Exclusive use of stats_ and the consumer side of stats_ring_ by a reader, draining first.
  class StatsHold {
   public:
    explicit StatsHold(const ControlLoop& loop);
    ~StatsHold();
    StatsHold(const StatsHold&) = delete;
    StatsHold& operator=(const StatsHold&) = delete;

   private:
    const ControlLoop& loop_;
  };
  void apply(const TickRecord& r) const noexcept;
  /// RT: hands over this tick's record and, unless a reader holds the statistics, applies
  /// every pending one.
  void account() noexcept;
  void publish_snapshot(bool running) noexcept;
  LoopMotion motion() const noexcept;
  /// The desired sample of joint j at this tick (a table's, or the stop's).
  TrajectorySample desired(std::size_t j) const noexcept;
  /// Takes a stop request, if there is a new one (RT).
  void take_stop_request() noexcept;
  /// Plans every joint's stop to rest (stop_) from its desired or measured state, and follows it
  /// from this tick's state; the first joint that cannot come to rest inside its soft limits.
  std::optional<std::uint32_t> plan_stops(bool from_measured) noexcept;
  /// The controlled stop of fault `kind`; false, reported, when it has to be a quick stop instead.
  bool begin_controlled_stop(FaultKind kind) noexcept;
  /// After a tick of a controlled stop: true when it ends now with a disable.
  bool stop_over(bool stop_requested) noexcept;

  /// Detects the faults of this tick, after read and control.
  std::optional<FaultKind> detect(hal::IoStatus read_status, std::uint32_t& joint) noexcept;
  /// Turns a fault into its reaction; returns true when the loop must end now.
  bool react(FaultKind kind, std::uint32_t joint) noexcept;
  void report(LoopEventKind kind, std::int64_t value, std::uint32_t joint = 0) noexcept;
  void publish(hal::IoStatus io, std::chrono::nanoseconds wake_latency, bool overran,
               MonotonicClock::time_point start, bool last) noexcept;

  const TrajectoryTable& table(std::size_t joint) const noexcept {
    return plans_.active() ? plans_.active()->tables[joint] : joints_[joint].table;
  }
  const IterativeLearning* learning(std::size_t joint) const noexcept {
    const LoopPlan* plan = plans_.active();
    if (!plan) return joints_[joint].learning.get();
    return joint < plan->learning.size() ? plan->learning[joint].get() : nullptr;
  }
  /// Takes the next offered plan, if there is one and the current plan has ended (RT).
  void take_offer() noexcept;

  hal::JointBus& bus_;
  std::vector<LoopJoint> joints_;
  PlanHandoff<LoopPlan> plans_;                // active() null: the joints' own tables
  std::atomic<std::uint64_t> stop_request_{0};  // stop_motion() → RT thread
  std::atomic<bool> estop_{false};
  std::vector<ControlStep> steps_;
  LoopSetup setup_;
  double period_s_;
  std::uint32_t ramp_ticks_;
  std::uint32_t rest_hold_ticks_;  // a controlled stop holds the joints at rest this long
  std::size_t max_settle_ticks_;   // ... but waits at most this long for them to be at rest
  SpscRing<TelemetrySample>& telemetry_;
  SpscRing<LoopEvent>& events_;
  Heartbeat& heartbeat_;
  OverrunPolicy overrun_policy_;
  PeriodicTimer timer_;
  // The statistics: whoever holds stats_busy_ owns stats_ and drains stats_ring_ (the RT thread
  // only ever tries; a reader waits).
  mutable LoopStats stats_;
  mutable SpscRing<TickRecord> stats_ring_{4096};
  mutable std::atomic<bool> stats_busy_{false};
  TickRecord record_;               // this tick's, RT thread only
  std::uint32_t unrecorded_ = 0;    // ticks lost on a full stats_ring_, RT thread only
  Seqlock<LoopSnapshot> snapshot_;

  // The running tick's state (RT thread only).
  std::uint64_t tick_ = 0;        ///< ticks since the first run
  std::size_t sample_ = 0;        ///< index into the tables
  std::size_t run_samples_ = 0;   ///< table samples of this run, hold included
  Phase phase_ = Phase::tracking;
  std::uint32_t rest_ticks_ = 0;  // a controlled stop's consecutive ticks at rest
  bool ramp_in_ = false;          ///< after resume(): the torque ramps up from zero
  std::uint32_t ramp_in_tick_ = 0;
  std::optional<DetectedFault> fault_;
  JointArray<hal::JointFeedback> feedback_;
  JointArray<hal::JointFeedback> previous_feedback_;
  JointArray<std::uint32_t> stale_ticks_;
  JointArray<double> torque_nm_;
  TelemetrySample sample_out_{};
  hal::IoStatus last_io_ = hal::IoStatus::ok;
  hal::IoStatus last_write_status_ = hal::IoStatus::ok;
  std::uint32_t bad_io_ticks_ = 0;  // consecutive
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::uint64_t missed_periods_ = 0;  // all runs, RT thread
  // stop_motion() (RT thread only).
  std::uint64_t stop_seen_ = 0;       // the last request taken
  std::uint64_t stop_id_ = 0;         // the stop being followed
  bool decelerating_ = false;         // following stop_ rather than a table
  std::size_t stop_tick_ = 0;
  std::size_t stop_ticks_ = 0;        // the longest joint's deceleration
  JointArray<StopProfile> stop_;
};

}  // namespace jointd
