#pragma once
// CLOCK_MONOTONIC as a std::chrono clock, so the loop's deadlines and timestamps cannot be mixed
// with wall-clock time by accident and convert to the timespec that clock_nanosleep takes
// (to_timespec(t.time_since_epoch()), util/time_conversion.hpp) without relying on how the
// standard library implements steady_clock.
//
// Real-time safe: now() reads the clock through the vDSO (no system call, no allocation).

#include <chrono>
#include <ctime>

namespace jointd {

struct MonotonicClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<MonotonicClock>;
  static constexpr bool is_steady = true;

  static time_point now() noexcept {
    timespec ts{};
    // Cannot fail: CLOCK_MONOTONIC always exists and ts is a valid address.
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return time_point{std::chrono::seconds{ts.tv_sec} + std::chrono::nanoseconds{ts.tv_nsec}};
  }
};

}  // namespace jointd
