#pragma once
// The real-time control loop. Each tick k:
//   wait for the deadline → bus.read(feedback) → u_j = controller_j(table_j[k], feedback_j)
//   → bus.write(u) → metrics, overrun policy, telemetry sample, heartbeat.
// Bus trouble stops the loop: a drive fault at once, late feedback / failed sends / bus errors
// after max_bad_io_ticks consecutive ticks (stale feedback must not drive the PD for long).
// The trajectory advances one sample per executed tick: when an overrun skips periods, the move
// is delayed by them rather than jumping θ_d (and the torque) forward; the overrun is counted,
// reported, and faults the loop through the overrun policy.
//
// run() is the RT thread's body: noexcept, and after construction nothing in it allocates,
// locks, logs or makes a system call other than the clock, the sleep and the bus's own I/O.

#include <atomic>
#include <optional>
#include <chrono>
#include <stop_token>
#include <vector>

#include "control/controller.hpp"
#include "control/tracking_metrics.hpp"
#include "hal/joint_bus.hpp"
#include "loop/latency_stats.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/periodic_timer.hpp"
#include "loop/spsc_ring.hpp"
#include "loop/telemetry.hpp"
#include "loop/watchdog_supervisor.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

struct LoopSetup {
  std::chrono::nanoseconds period{1'000'000};
  std::chrono::nanoseconds feedback_budget{0};  ///< how long read() may wait after the wake-up
  std::size_t total_ticks = 0;                  ///< then the loop ends (completed)
  OverrunLimits overrun;
  std::uint32_t max_bad_io_ticks = 3;  ///< consecutive not-ok ticks that end the loop; 0: never
};

enum class LoopEnd : std::uint8_t { completed, stop_requested, overrun_fault, drive_fault, bus_fault };

std::string_view to_string(LoopEnd end) noexcept;

/// Counters and distributions of a run; complete once run() has returned.
struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;         ///< ticks that overran
  std::uint64_t missed_periods = 0;   ///< periods skipped by those overruns
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t io_problem_ticks = 0;  ///< ticks whose read or write was not ok
  long minor_faults_in_loop = 0;       ///< getrusage(RUSAGE_THREAD) delta over the loop
  // Ranges: 20 ms of wake-up latency in 1 µs bins; 20 ms of tick time in 100 ns bins (on CAN the
  // tick includes the wait for the drives' feedback). Beyond, only the exact maximum is kept.
  LatencyStats wake_latency{std::chrono::microseconds{1}, 20'000};
  LatencyStats compute{std::chrono::nanoseconds{100}, 200'000};
  std::vector<TrackingMetrics> tracking;  ///< per joint
  std::vector<double> theta_max_rad;      ///< per joint, for the percent error
};

class ControlLoop {
 public:
  /// Start-up: tables and controllers per joint, as many as bus.joint_count().
  ControlLoop(hal::JointBus& bus, std::vector<TrajectoryTable> tables, std::vector<Controller> controllers,
              const LoopSetup& setup, SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events,
              Heartbeat& heartbeat);

  /// The RT thread's body. Returns when the trajectory is done, stop is requested or the
  /// overrun policy trips.
  LoopEnd run(std::stop_token stop) noexcept;

  /// Ticks run and ticks overrun so far; readable from any thread while the loop runs.
  std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  const LoopStats& stats() const noexcept { return stats_; }

 private:
  /// One tick; returns its combined bus I/O status.
  hal::IoStatus tick(std::uint64_t k, std::chrono::nanoseconds wake_latency, bool overran) noexcept;
  /// The end the tick's I/O status calls for, if any.
  std::optional<LoopEnd> io_verdict(hal::IoStatus io) noexcept;
  void report(std::uint64_t k, LoopEventKind kind, std::int64_t value) noexcept;

  hal::JointBus& bus_;
  std::vector<TrajectoryTable> tables_;
  std::vector<Controller> controllers_;
  LoopSetup setup_;
  SpscRing<TelemetrySample>& telemetry_;
  SpscRing<LoopEvent>& events_;
  Heartbeat& heartbeat_;
  OverrunPolicy overrun_policy_;
  PeriodicTimer timer_;
  LoopStats stats_;
  JointArray<hal::JointFeedback> feedback_;
  JointArray<double> torque_nm_;
  hal::IoStatus last_io_ = hal::IoStatus::ok;
  std::uint32_t bad_io_ticks_ = 0;  // consecutive
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> overruns_{0};
};

}  // namespace jointd
