#pragma once
// The real-time control loop. Each tick k:
//   wait for the deadline → bus.read(feedback) → u_j = controller_j(table_j[k], feedback_j)
//   → limits_j(u_j) → faults? → bus.write(u) or bus.halt() → metrics, telemetry, heartbeat.
//
// Faults (safety/fault.hpp, docs/faults.md) are detected in the tick and reacted to in the same
// tick, through one place (react()): the configured reaction of the fault table is
//   quick_stop / disable  bus.halt(...) instead of this tick's write; the loop ends;
//   controlled_stop       from this tick on the torque ramps over faults.controlled_stop_s from
//                         the last one sent to the model's gravity-holding torque (plus the PD's
//                         damping, −k_d·θ̇, so that the joint comes to rest), then bus.halt(disable).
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
// last sample until offer() hands it a new plan, which it takes at the next tick boundary.
//
// run() is the RT thread's body: noexcept, and after construction nothing in it allocates,
// locks, logs or makes a system call other than the clock, the sleep and the bus's own I/O.
// offer() and emergency_stop() may be called from any one other thread while it runs; resume()
// (not real-time) only while run() is not running.

#include <atomic>
#include <memory>
#include <chrono>
#include <optional>
#include <stop_token>
#include <vector>

#include "control/controller.hpp"
#include "control/joint_limits.hpp"
#include "control/tracking_metrics.hpp"
#include "hal/joint_bus.hpp"
#include "loop/latency_stats.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/periodic_timer.hpp"
#include "loop/spsc_ring.hpp"
#include "loop/telemetry.hpp"
#include "loop/watchdog_supervisor.hpp"
#include "safety/fault.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// One joint as the loop runs it.
struct LoopJoint {
  TrajectoryTable table;
  Controller controller;
  JointLimits limits;
  PendulumParams model;  ///< the controller's model: the controlled stop's gravity-holding torque
};

/// Trajectories to follow from the next tick on, one table per joint, each starting at the
/// joint's current θ_d (service mode: a move, or a hold). Built off the RT thread.
struct LoopPlan {
  std::uint64_t id = 0;  ///< > 0, the requester's; shown in telemetry
  std::vector<TrajectoryTable> tables;
};

struct LoopSetup {
  std::chrono::nanoseconds period{1'000'000};
  std::chrono::nanoseconds feedback_budget{0};  ///< how long read() may wait after the wake-up
  std::size_t hold_ticks = 0;                   ///< after the longest table, hold its end this long
  OverrunLimits overrun;
  std::uint32_t max_bad_io_ticks = 3;  ///< consecutive not-ok ticks that are a fault; 0: never
  FaultSettings faults;
  bool service = false;  ///< hold the end of a trajectory and wait for plans, instead of completing
  /// Not service: what the end of the trajectory does. jointd's config defaults to hold
  /// (config/daemon_config.hpp); quick_stop here is what the loop did before it was a choice.
  OnComplete on_complete = OnComplete::quick_stop;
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
  std::uint64_t saturated_ticks = 0;   ///< joint-ticks whose torque was saturated or rate limited
  long minor_faults_in_loop = 0;       ///< getrusage(RUSAGE_THREAD) delta over the loop
  // Ranges: 20 ms of wake-up latency in 1 µs bins; 20 ms of tick time in 100 ns bins (on CAN the
  // tick includes the wait for the drives' feedback). Beyond, only the exact maximum is kept.
  LatencyStats wake_latency{std::chrono::microseconds{1}, 20'000};
  LatencyStats compute{std::chrono::nanoseconds{100}, 200'000};
  std::vector<TrackingMetrics> tracking;  ///< per joint, over the ticks that tracked a trajectory
  std::vector<double> theta_max_rad;      ///< per joint, for the percent error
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

  /// Hands the running loop a plan, taken at the next tick boundary once the torque ramp-in after
  /// resume() is over (the old one is freed here,
  /// on the caller's thread, at a later offer). False, and the plan untaken, when the previous
  /// offer has not been taken yet. Not real-time; one calling thread.
  bool offer(std::unique_ptr<LoopPlan>& plan);
  /// The fault emergency_stop at the next tick: its reaction (quick stop by default). Any thread.
  void emergency_stop() noexcept { estop_.store(true, std::memory_order_release); }

  /// The measured state of each joint at the last tick (not real-time: after run() returned).
  std::vector<JointState> last_states() const;
  /// The sample of each joint's table where the last run stopped following it.
  std::size_t last_sample() const noexcept { return sample_; }

  /// Ticks run and ticks overrun so far; readable from any thread while the loop runs.
  std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  const LoopStats& stats() const noexcept { return stats_; }

 private:
  enum class Phase : std::uint8_t { tracking, stopping };

  /// Detects the faults of this tick, after read and control.
  std::optional<FaultKind> detect(hal::IoStatus read_status, std::uint32_t& joint) noexcept;
  /// Turns a fault into its reaction; returns true when the loop must end now.
  bool react(FaultKind kind, std::uint32_t joint) noexcept;
  void report(LoopEventKind kind, std::int64_t value, std::uint32_t joint = 0) noexcept;
  void publish(hal::IoStatus io, std::chrono::nanoseconds wake_latency, bool overran,
               MonotonicClock::time_point start) noexcept;

  const TrajectoryTable& table(std::size_t joint) const noexcept {
    return active_ ? active_->tables[joint] : joints_[joint].table;
  }
  /// Takes an offered plan, if there is one (RT).
  void take_offer() noexcept;

  hal::JointBus& bus_;
  std::vector<LoopJoint> joints_;
  LoopPlan* active_ = nullptr;                 // null: the joints' own tables
  std::atomic<LoopPlan*> offered_{nullptr};    // offer() → RT thread
  std::atomic<LoopPlan*> retired_{nullptr};    // RT thread → offer(), which frees it
  std::atomic<bool> estop_{false};
  std::vector<TorqueLimiter> limiters_;
  LoopSetup setup_;
  double period_s_;
  std::uint32_t ramp_ticks_;
  SpscRing<TelemetrySample>& telemetry_;
  SpscRing<LoopEvent>& events_;
  Heartbeat& heartbeat_;
  OverrunPolicy overrun_policy_;
  PeriodicTimer timer_;
  LoopStats stats_;

  // The running tick's state (RT thread only).
  std::uint64_t tick_ = 0;        ///< ticks since the first run
  std::size_t sample_ = 0;        ///< index into the tables
  std::size_t run_samples_ = 0;   ///< table samples of this run, hold included
  Phase phase_ = Phase::tracking;
  std::uint32_t ramp_tick_ = 0;
  bool ramp_in_ = false;          ///< after resume(): the torque ramps up from zero
  std::uint32_t ramp_in_tick_ = 0;
  std::optional<DetectedFault> fault_;
  JointArray<hal::JointFeedback> feedback_;
  JointArray<hal::JointFeedback> previous_feedback_;
  JointArray<std::uint32_t> stale_ticks_;
  JointArray<double> ramp_from_nm_;
  JointArray<double> torque_nm_;
  TelemetrySample sample_out_{};
  hal::IoStatus last_io_ = hal::IoStatus::ok;
  hal::IoStatus last_write_status_ = hal::IoStatus::ok;
  std::uint32_t bad_io_ticks_ = 0;  // consecutive
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> overruns_{0};
};

}  // namespace jointd
