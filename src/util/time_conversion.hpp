#pragma once
// The two conversions between time as the config and the system calls have it and std::chrono:
// seconds (a config's double) to nanoseconds, and a duration to the timespec that clock_nanosleep,
// ppoll and sigtimedwait take. A time point of MonotonicClock converts through its
// time_since_epoch(). Real-time safe: noexcept, no allocation.

#include <chrono>
#include <cmath>
#include <ctime>

namespace jointd {

/// `s` seconds as nanoseconds, rounded to the nearest (a config's 0.001 is exactly 1 ms).
inline std::chrono::nanoseconds seconds_to_ns(double s) noexcept {
  return std::chrono::nanoseconds(std::llround(s * 1e9));
}

/// A duration as a timespec, normalised (0 <= tv_nsec < 10^9; a kernel takes nothing else, EINVAL).
inline timespec to_timespec(std::chrono::nanoseconds duration) noexcept {
  const auto whole_s = std::chrono::floor<std::chrono::seconds>(duration);
  return timespec{static_cast<std::time_t>(whole_s.count()), static_cast<long>((duration - whole_s).count())};
}

}  // namespace jointd
