#include "loop/periodic_timer.hpp"

#include <cerrno>
#include <stdexcept>
#include <string>

namespace jointd {

PeriodicTimer::PeriodicTimer(std::chrono::nanoseconds period) : period_(period) {
  if (period <= std::chrono::nanoseconds::zero())
    throw std::invalid_argument("PeriodicTimer period must be positive, got " +
                                std::to_string(period.count()) + " ns");
}

void PeriodicTimer::start() noexcept { deadline_ = MonotonicClock::now() + period_; }

TimerTick PeriodicTimer::wait() noexcept {
  const timespec until = MonotonicClock::to_timespec(deadline_);
  // clock_nanosleep returns the error instead of setting errno. Besides EINTR it can only report
  // arguments this class never passes (an invalid clock or timespec), so those need no handling.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr) == EINTR) {
  }
  const MonotonicClock::time_point wake = MonotonicClock::now();
  const DeadlineStep step = next_deadline(deadline_, wake, period_);
  const TimerTick tick{deadline_, wake - deadline_, step.missed_periods};
  deadline_ = step.next_deadline;
  return tick;
}

}  // namespace jointd
