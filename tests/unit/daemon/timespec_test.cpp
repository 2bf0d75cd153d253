// Issue 12.10: jointd waited for its stop signals with timespec{0, ns}; from 1 s on, ns ≥ 10⁹ is
// EINVAL and sigtimedwait returned at once (the supervision loop would have spun).
#include <gtest/gtest.h>

#include <cerrno>
#include <pthread.h>

#include <chrono>
#include <csignal>
#include <tuple>

#include "daemon/daemon.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;

TEST(ToTimespec, SplitsIntoSecondsAndNanosecondsBelowOneSecond) {
  for (const auto [d, s, ns] : {std::tuple{0ns, 0L, 0L}, {100ms, 0L, 100'000'000L}, {999'999'999ns, 0L, 999'999'999L},
                                {1s, 1L, 0L}, {1500ms, 1L, 500'000'000L}, {3600s + 7ns, 3600L, 7L}}) {
    const timespec ts = to_timespec(d);
    EXPECT_EQ(ts.tv_sec, s) << d.count();
    EXPECT_EQ(ts.tv_nsec, ns) << d.count();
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
