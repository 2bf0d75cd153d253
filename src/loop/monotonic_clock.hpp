#pragma once
// The loop's clock: std::chrono::steady_clock, which libstdc++ and libc++ implement on Linux with
// CLOCK_MONOTONIC (a unit test checks it). So its time points are CLOCK_MONOTONIC times, shared
// with the HAL's deadlines, and convert to the timespec that clock_nanosleep takes.
//
// Real-time safe: now() reads the clock through the vDSO (no system call, no allocation).

#include <chrono>
#include <ctime>

namespace jointd {

using MonotonicClock = std::chrono::steady_clock;

/// A CLOCK_MONOTONIC time as clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, ...) takes it.
inline timespec to_timespec(MonotonicClock::time_point t) noexcept {
  const auto since_epoch = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch());
  const auto whole_s = std::chrono::floor<std::chrono::seconds>(since_epoch);
  return timespec{static_cast<std::time_t>(whole_s.count()), static_cast<long>((since_epoch - whole_s).count())};
}

}  // namespace jointd
