#pragma once
// The loop's statistics (LoopStats), fed by the RT thread one LoopTickRecord per tick through a
// ring that whoever holds the statistics drains: readers on other threads never see a
// half-applied tick and never make the RT thread wait.
//
// account() (RT) pushes the tick's record, then — unless a reader holds the statistics — applies
// at most max_per_tick pending records: after a reader held them for a while (up to the ring's
// kRingRecords ticks pile up), the backlog is worked off over the next ticks instead of in one,
// so no tick pays for a reader's stall (docs/performance.md has the figures). A reader (read())
// waits for the RT thread to finish one account() (a few µs at most) and applies everything
// pending before it looks. Ticks that find the ring full are counted (ticks_unrecorded); the
// count travels with the next record the ring takes.
//
// account() is noexcept, allocation-free and bounded: real-time safe. read() is not real-time.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "control/tracking_metrics.hpp"
#include "loop/arm_tick.hpp"
#include "loop/latency_stats.hpp"
#include "loop/spsc_ring.hpp"

namespace jointd {

/// Counters and distributions of a run; complete once run() has returned.
struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;        ///< ticks that overran
  std::uint64_t missed_periods = 0;  ///< periods skipped by those overruns
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t io_problem_ticks = 0;  ///< ticks whose read or write was not ok
  std::uint64_t saturated_ticks =
      0;                          ///< joint-ticks whose torque was saturated or rate limited (StepOutput::saturated)
  long minor_faults_in_loop = 0;  ///< getrusage(RUSAGE_THREAD) delta over the loop
  // Ranges: 20 ms of wake-up latency in 1 µs bins; 20 ms of tick time in 100 ns bins (on CAN the
  // tick includes the wait for the drives' feedback). Beyond, only the exact maximum is kept.
  LatencyStats wake_latency{std::chrono::microseconds{1}, 20'000};
  LatencyStats compute{std::chrono::nanoseconds{100}, 200'000};
  std::vector<TrackingMetrics> tracking;  ///< per joint, over the ticks that tracked a trajectory
  std::vector<double> theta_max_rad;      ///< per joint, for the percent error
  /// Ticks missing from all of the above because a reader held the statistics for longer than
  /// the ring of pending ticks lasts (kRingRecords ticks); 0 unless a reader stalled.
  std::uint64_t ticks_unrecorded = 0;
};

class StatsDrain {
 public:
  static constexpr std::size_t kRingRecords = 4096;
  /// Pending records one account() applies at most: 64 take ~1.2 µs here (bench/stats_drain.cpp),
  /// and a full ring is worked off in 65 ticks.
  static constexpr std::size_t kMaxAppliedPerTick = 64;

  /// Start-up (allocates): one entry of theta_max_rad per joint.
  explicit StatsDrain(const std::vector<double>& theta_max_rad, std::size_t max_per_tick = kMaxAppliedPerTick);
  StatsDrain(const StatsDrain&) = delete;
  StatsDrain& operator=(const StatsDrain&) = delete;

  /// RT: hands over `record` (then cleared) and applies at most max_per_tick pending records,
  /// unless a reader holds the statistics. Returns how many it applied.
  std::size_t account(LoopTickRecord& record) noexcept;

  /// Calls f(const LoopStats&) with every tick accounted so far applied. Any thread, not real-time.
  template <typename F>
  decltype(auto) read(F&& f) const {
    const Hold hold(*this);
    return std::forward<F>(f)(std::as_const(stats_));
  }

 private:
  /// Exclusive use of stats_ and the consumer side of ring_ by a reader, draining first.
  class Hold {
   public:
    explicit Hold(const StatsDrain& drain);
    ~Hold();
    Hold(const Hold&) = delete;
    Hold& operator=(const Hold&) = delete;

   private:
    const StatsDrain& drain_;
  };
  void apply(const LoopTickRecord& r) const noexcept;

  std::size_t max_per_tick_;
  // Whoever holds busy_ owns stats_ and drains ring_ (the RT thread only ever tries; a reader waits).
  mutable LoopStats stats_;
  mutable SpscRing<LoopTickRecord> ring_{kRingRecords};
  mutable std::atomic<bool> busy_{false};
  std::uint32_t unrecorded_ = 0;  // ticks lost on a full ring_, RT thread only
};

}  // namespace jointd
