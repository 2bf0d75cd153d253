// jointd once waited for its stop signals with timespec{0, ns}; from 1 s on, ns ≥ 10⁹ is
// EINVAL and sigtimedwait returned at once (the supervision loop would have spun).
#include <gtest/gtest.h>

#include <cerrno>
#include <pthread.h>

#include <chrono>
#include <csignal>

#include "daemon/daemon.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;

TEST(ToTimespec, SplitsIntoSecondsAndNanosecondsBelowOneSecond) {
  struct Case {
    std::chrono::nanoseconds duration;
    long sec, nsec;
  };
  const Case cases[] = {{0ns, 0, 0},      {100ms, 0, 100'000'000},       {999'999'999ns, 0, 999'999'999},
                        {1s, 1, 0},       {1500ms, 1, 500'000'000},      {3600s + 7ns, 3600, 7}};
  for (const Case& c : cases) {
    const timespec ts = to_timespec(c.duration);
    EXPECT_EQ(ts.tv_sec, c.sec) << c.duration.count();
    EXPECT_EQ(ts.tv_nsec, c.nsec) << c.duration.count();
  }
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
