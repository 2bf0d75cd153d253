#include "loop/periodic_timer.hpp"

#include <cerrno>
#include <stdexcept>
#include <string>

#include "util/time_conversion.hpp"

namespace jointd {
namespace {

void sleep_until(MonotonicClock::time_point t) noexcept {
  const timespec until = to_timespec(t.time_since_epoch());
  // clock_nanosleep returns the error instead of setting errno. Besides EINTR it can only report
  // arguments this class never passes (an invalid clock or timespec), so those need no handling.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
  }
}

/// Tells the CPU this is a busy-wait (less power, and the sibling hyperthread gets the core).
inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

/// The first clock reading at or after t.
MonotonicClock::time_point spin_until(MonotonicClock::time_point t) noexcept {
  MonotonicClock::time_point now = MonotonicClock::now();
  while (now < t) {
    cpu_relax();
    now = MonotonicClock::now();
  }
  return now;
}

}  // namespace

PeriodicTimer::PeriodicTimer(std::chrono::nanoseconds period, std::chrono::nanoseconds spin)
    : period_(period), spin_(spin) {
  if (period <= std::chrono::nanoseconds::zero())
    throw std::invalid_argument("PeriodicTimer period must be positive, got " + std::to_string(period.count()) + " ns");
  if (spin < std::chrono::nanoseconds::zero() || spin >= period)
    throw std::invalid_argument("PeriodicTimer spin must be at least 0 and shorter than the period (" +
                                std::to_string(period.count()) + " ns), got " + std::to_string(spin.count()) + " ns");
}

void PeriodicTimer::start() noexcept { deadline_ = MonotonicClock::now() + period_; }

TimerTick PeriodicTimer::wait() noexcept {
  sleep_until(deadline_ - spin_);
  const MonotonicClock::time_point wake = spin_until(deadline_);
  const DeadlineStep step = next_deadline(deadline_, wake, period_);
  const TimerTick tick{deadline_, wake - deadline_, step.missed_periods};
  deadline_ = step.next_deadline;
  return tick;
}

}  // namespace jointd
