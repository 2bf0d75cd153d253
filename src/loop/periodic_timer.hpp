#pragma once
// Periodic wake-ups on absolute CLOCK_MONOTONIC deadlines, the RT loop's clock.
//
// Deadlines are d_k = d_0 + k·period, so the loop does not drift however long each tick takes.
// Overrun: a tick that starts (wakes) later than its deadline by more than one period. The
// deadlines that passed meanwhile are skipped rather than replayed back to back: the next
// deadline is the first d_0 + k·period at or after the wake-up, and the number of periods skipped
// is reported so the caller can count the overrun (and, if it follows wall-clock time, advance
// its tick counter by 1 + missed_periods). A tick up to one period late is just late: the next
// deadline is the following one, which may already have passed, so the loop catches up.
//
// next_deadline() is the pure arithmetic of that rule; PeriodicTimer adds the clock and the
// sleep. Its constructor validates the period and the spin (start-up); start() and wait() are
// noexcept and real-time safe (clock_gettime through the vDSO and clock_nanosleep, nothing else)
// and are called from the loop's thread only.
//
// Spin tail (optional, spin > 0): wait() sleeps until deadline − spin and then reads the clock in
// a busy loop until the deadline, so the tick starts within the clock's read time of its deadline
// whenever the sleep's own wake-up latency is below spin. The price is the CPU: the loop's core is
// busy for up to spin in every period (docs/performance.md, "SYNC send error").

#include <chrono>
#include <cstdint>

#include "util/monotonic_clock.hpp"

namespace jointd {

/// Where the deadline goes after a wake-up, and how many periods that skipped.
struct DeadlineStep {
  MonotonicClock::time_point next_deadline;
  std::int64_t missed_periods = 0;  ///< > 0 exactly when the tick overran
};

/// The deadline after `deadline` given that the tick woke at `wake`: deadline + k·period with k
/// the smallest integer ≥ 1 for which it is not earlier than `wake`; missed_periods = k − 1.
/// Precondition: period > 0.
[[nodiscard]] constexpr DeadlineStep next_deadline(MonotonicClock::time_point deadline, MonotonicClock::time_point wake,
                                                   std::chrono::nanoseconds period) noexcept {
  const std::chrono::nanoseconds lateness = wake - deadline;
  // k = ceil(lateness / period), written so that it cannot overflow.
  const std::int64_t k = lateness.count() <= period.count() ? 1 : (lateness.count() - 1) / period.count() + 1;
  return {deadline + k * period, k - 1};
}

/// One wake-up of PeriodicTimer::wait().
struct TimerTick {
  MonotonicClock::time_point deadline;  ///< the deadline this wait slept until
  std::chrono::nanoseconds latency{};   ///< actual wake-up − deadline
  std::int64_t missed_periods = 0;      ///< periods skipped after this tick (see next_deadline)

  bool overran() const noexcept { return missed_periods > 0; }
};

class PeriodicTimer {
 public:
  /// Start-up. Throws std::invalid_argument unless period > 0 and 0 ≤ spin < period.
  explicit PeriodicTimer(std::chrono::nanoseconds period,
                         std::chrono::nanoseconds spin = std::chrono::nanoseconds::zero());

  /// Sets the first deadline one period from now. Call on the loop's thread before the first wait.
  void start() noexcept;

  /// Sleeps until the current deadline − spin (retrying the same time after a signal), spins on
  /// the clock until the deadline, then moves the deadline on by the overrun rule. Never returns
  /// before the deadline; returns at once if it has already passed.
  [[nodiscard]] TimerTick wait() noexcept;

  std::chrono::nanoseconds period() const noexcept { return period_; }
  std::chrono::nanoseconds spin() const noexcept { return spin_; }

 private:
  std::chrono::nanoseconds period_;
  std::chrono::nanoseconds spin_;
  MonotonicClock::time_point deadline_{};
};

}  // namespace jointd
