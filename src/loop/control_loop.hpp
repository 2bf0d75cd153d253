#pragma once
// The real-time control loop: the arm's tick (loop/arm_tick.hpp: the control steps, the faults and
// their reactions, the stops, the plans — everything the offline simulator runs too) on a fixed-rate
// timer, against the bus, with the rings around it. Each tick k:
//   wait for the deadline → bus.read(feedback) → ArmTick::tick → bus.write(u) and/or bus.halt()
//   → telemetry, events, statistics, snapshot, heartbeat.
// run() ends when the tick halts the drives (the trajectory done, or a fault's reaction carried out).
// A stop request (SIGTERM: run()'s stop token) is the fault stop_requested.
//
// The trajectory advances one sample per executed tick: when an overrun skips periods, the move
// is delayed by them rather than jumping θ_d (and the torque) forward.
//
// What the loop is doing is published every tick as one consistent LoopSnapshot (a seqlock,
// loop/seqlock.hpp), and its statistics as one record per tick (loop/stats_drain.hpp): readers on
// other threads never see a half-written tick and never make the RT thread wait.
//
// run() is the RT thread's body: noexcept, and after construction nothing in it allocates,
// locks, logs or makes a system call other than the clock, the sleep and the bus's own I/O.
// offer(), stop_motion(), emergency_stop(), snapshot() and read_stats() may be called from other
// threads while it runs (offer() from one thread only); resume() and monitor() (not real-time)
// only while run() is not running.

#include <atomic>
#include <chrono>
#include <memory>
#include <stop_token>
#include <utility>
#include <vector>

#include "hal/joint_bus.hpp"
#include "loop/arm_tick.hpp"
#include "loop/periodic_timer.hpp"
#include "loop/seqlock.hpp"
#include "loop/spsc_ring.hpp"
#include "loop/stats_drain.hpp"
#include "loop/telemetry.hpp"
#include "loop/watchdog_supervisor.hpp"

namespace jointd {

class ControlLoop {
 public:
  /// snapshot() gives up after this many rounds of Seqlock::read()'s attempts, a yield between two.
  static constexpr int kSnapshotRounds = 100;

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
  bool offer(std::unique_ptr<LoopPlan>& plan) { return arm_.offer(plan); }
  /// At the next tick (after taking an offered plan, if there is one): the desired trajectory of
  /// every joint decelerates from its current θ_d, θ̇_d, θ̈_d to rest (LoopSetup::faults'
  /// controlled_stop_s, longer if the joint's torque limit needs it) and holds there; the snapshot
  /// shows plan_id `id` (> 0, the requester's) and motion decelerating, then stopped. The plans
  /// offered with a smaller id and not taken yet are dropped; a plan offered later starts once at
  /// rest. Any thread; a request with the id of the last one is ignored.
  void stop_motion(std::uint64_t id) noexcept { stop_request_.store(id, std::memory_order_release); }
  /// The fault emergency_stop at the next tick: its reaction (quick stop by default). Any thread.
  void emergency_stop() noexcept { estop_.store(true, std::memory_order_release); }

  /// The state after the last tick, whole. Any thread, wait-free for the loop; bounded
  /// (kSnapshotRounds): should a publish never be seen whole, a default LoopSnapshot (halted, cycle 0).
  LoopSnapshot snapshot() const noexcept;
  /// Calls f(const LoopStats&) with the statistics of every tick so far, consistent (all of a
  /// tick or none of it). Any thread, not real-time: it may wait for the loop to finish
  /// accounting one tick; the loop never waits for it.
  template <typename F>
  decltype(auto) read_stats(F&& f) const {
    return stats_.read(std::forward<F>(f));
  }
  /// While run() is not running (halted after a fault): reads the joints' feedback and publishes
  /// it in the snapshot, so that status is not frozen while the drives are off. Not real-time.
  void monitor() noexcept;
  /// Each tick's wait for feedback after its wake-up (LoopSetup::feedback_budget), fixed once the
  /// drives are enabled. Only while run() is not running.
  void set_feedback_budget(std::chrono::nanoseconds budget) noexcept { feedback_budget_ = budget; }

  /// The measured state of each joint at the last tick (not real-time: after run() returned).
  std::vector<JointState> last_states() const;
  /// Joint j's adaptive estimator (null: it does not adapt). Not real-time: while run() is not running.
  const AdaptiveFeedforward* adaptive(std::size_t j) const noexcept { return arm_.step(j).adaptive(); }
  /// The sample of each joint's table where the last run stopped following it.
  std::size_t last_sample() const noexcept { return arm_.last_sample(); }

  /// Ticks run and ticks overrun so far; readable from any thread while the loop runs.
  std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  /// The statistics, for the end-of-run summary: only once run() has returned for good (no
  /// reader may hold them either). Any other time: read_stats().
  const LoopStats& stats() const {
    return read_stats([](const LoopStats& st) -> const LoopStats& { return st; });
  }

 private:
  /// After the tick's I/O: telemetry, events, statistics, snapshot, heartbeat.
  void publish(const ArmTickOutput& out, hal::IoStatus io, const TimerTick& wake,
               MonotonicClock::time_point start) noexcept;
  void report(const LoopEvent& event) noexcept;
  /// The tick's snapshot with the drives' states, published whole.
  void publish_snapshot(bool running) noexcept;

  hal::JointBus& bus_;
  ArmTick arm_;
  std::chrono::nanoseconds feedback_budget_;
  std::atomic<std::uint64_t> stop_request_{0};  // stop_motion() → RT thread
  std::atomic<bool> estop_{false};
  SpscRing<TelemetrySample>& telemetry_;
  SpscRing<LoopEvent>& events_;
  Heartbeat& heartbeat_;
  PeriodicTimer timer_;
  StatsDrain stats_;
  LoopTickRecord record_;  // this tick's, RT thread only
  Seqlock<LoopSnapshot> snapshot_;
  hal::IoStatus last_io_ = hal::IoStatus::ok;
  hal::IoStatus last_write_status_ = hal::IoStatus::ok;
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> overruns_{0};
};

}  // namespace jointd
