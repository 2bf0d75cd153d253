// seconds_to_ns and to_timespec (util/time_conversion.hpp). jointd once waited for its stop
// signals with timespec{0, ns}; from 1 s on, ns >= 10^9 is EINVAL and sigtimedwait returned at once
// (the supervision loop would have spun).
#include "util/time_conversion.hpp"

#include <gtest/gtest.h>

#include <pthread.h>
#include <cerrno>

#include <chrono>
#include <csignal>

#include "util/monotonic_clock.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;

TEST(SecondsToNs, RoundsToTheNearestNanosecond) {
  EXPECT_EQ(seconds_to_ns(0.001), 1ms);  // 0.001 * 1e9 is 999999.99999...: rounded, not cut
  EXPECT_EQ(seconds_to_ns(2.5e-4), 250us);
  EXPECT_EQ(seconds_to_ns(1.0000000004), 1s);
  EXPECT_EQ(seconds_to_ns(1.0000000006), 1s + 1ns);
  EXPECT_EQ(seconds_to_ns(0.0), 0ns);
}

TEST(ToTimespec, SplitsIntoSecondsAndNanosecondsBelowOneSecond) {
  struct Case {
    std::chrono::nanoseconds duration;
    long sec, nsec;
  };
  const Case cases[] = {{0ns, 0, 0}, {100ms, 0, 100'000'000},  {999'999'999ns, 0, 999'999'999},
                        {1s, 1, 0},  {1500ms, 1, 500'000'000}, {3600s + 7ns, 3600, 7}};
  for (const Case& c : cases) {
    const timespec ts = to_timespec(c.duration);
    EXPECT_EQ(ts.tv_sec, c.sec) << c.duration.count();
    EXPECT_EQ(ts.tv_nsec, c.nsec) << c.duration.count();
  }
}

TEST(ToTimespec, TakesAMonotonicTimePointSinceItsEpoch) {
  const timespec ts = to_timespec(MonotonicClock::time_point{3s + 141'592'653ns}.time_since_epoch());
  EXPECT_EQ(ts.tv_sec, 3);
  EXPECT_EQ(ts.tv_nsec, 141'592'653);
}

TEST(ToTimespec, SigtimedwaitAcceptsItAndWaitsTheWholeTime) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR2);  // never sent: the wait times out
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  const timespec ts = to_timespec(1100ms);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(sigtimedwait(&set, nullptr, &ts), -1);
  EXPECT_EQ(errno, EAGAIN);  // timed out, not EINVAL
  EXPECT_GE(std::chrono::steady_clock::now() - start, 1000ms);
}

}  // namespace
}  // namespace jointd
