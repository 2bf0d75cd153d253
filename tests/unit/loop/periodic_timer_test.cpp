#include "loop/periodic_timer.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace jointd {
namespace {

using std::chrono::nanoseconds;
using namespace std::chrono_literals;
using Time = MonotonicClock::time_point;

// The rule stated in the header, by enumeration: the first deadline + k·period (k ≥ 1) that is
// not earlier than the wake-up.
DeadlineStep reference_step(Time deadline, Time wake, nanoseconds period) {
  std::int64_t k = 1;
  while (deadline + k * period < wake) ++k;
  return {deadline + k * period, k - 1};
}

TEST(NextDeadline, MatchesTheRuleForEveryLatenessOfSmallPeriods) {
  for (const Time deadline : {Time{0ns}, Time{1000ns}, Time{123'456'789ns}}) {
    for (std::int64_t period_ns = 1; period_ns <= 16; ++period_ns) {
      const nanoseconds period{period_ns};
      for (std::int64_t lateness_ns = -3 * period_ns; lateness_ns <= 12 * period_ns + 1; ++lateness_ns) {
        const Time wake = deadline + nanoseconds{lateness_ns};
        const DeadlineStep step = next_deadline(deadline, wake, period);
        const DeadlineStep expected = reference_step(deadline, wake, period);
        SCOPED_TRACE(::testing::Message() << "period " << period_ns << " ns, lateness " << lateness_ns << " ns");
        ASSERT_EQ(step.next_deadline, expected.next_deadline);
        ASSERT_EQ(step.missed_periods, expected.missed_periods);
        // An overrun is exactly a wake-up more than one period late, and only past deadlines are skipped.
        ASSERT_EQ(step.missed_periods > 0, lateness_ns > period_ns);
        ASSERT_GE(step.next_deadline, wake);
        if (step.missed_periods > 0) {
          ASSERT_LT(step.next_deadline - period, wake);
        }
      }
    }
  }
}

TEST(NextDeadline, LateWithinOnePeriodKeepsTheSchedule) {
  const Time d{10ms};
  EXPECT_EQ(next_deadline(d, d, 1ms).next_deadline, d + 1ms);
  EXPECT_EQ(next_deadline(d, d + 500us, 1ms).next_deadline, d + 1ms);
  // Exactly one period late: the next deadline is now, and nothing was missed.
  const DeadlineStep on_the_edge = next_deadline(d, d + 1ms, 1ms);
  EXPECT_EQ(on_the_edge.next_deadline, d + 1ms);
  EXPECT_EQ(on_the_edge.missed_periods, 0);
}

TEST(NextDeadline, OverrunSkipsThePassedDeadlines) {
  const Time d{10ms};
  const DeadlineStep just_over = next_deadline(d, d + 1ms + 1ns, 1ms);
  EXPECT_EQ(just_over.next_deadline, d + 2ms);
  EXPECT_EQ(just_over.missed_periods, 1);
  const DeadlineStep long_stall = next_deadline(d, d + 2500us, 1ms);
  EXPECT_EQ(long_stall.next_deadline, d + 3ms);
  EXPECT_EQ(long_stall.missed_periods, 2);
}

TEST(NextDeadline, HandlesLongStallsFarFromTheEpoch) {
  const Time d{nanoseconds{4'000'000'000'000'000'000}};  // 127 years of uptime
  const DeadlineStep step = next_deadline(d, d + 3600s + 1ns, 1ms);
  EXPECT_EQ(step.next_deadline, d + 3600s + 1ms);
  EXPECT_EQ(step.missed_periods, 3'600'000);
}

static_assert(next_deadline(Time{0ns}, Time{25ns}, 10ns).missed_periods == 2, "usable at compile time");

TEST(PeriodicTimer, RejectsNonPositivePeriods) {
  EXPECT_THROW(PeriodicTimer(0ns), std::invalid_argument);
  EXPECT_THROW(PeriodicTimer(-1ms), std::invalid_argument);
}

TEST(PeriodicTimer, RejectsASpinThatIsNegativeOrNotShorterThanThePeriod) {
  EXPECT_THROW(PeriodicTimer(1ms, -1ns), std::invalid_argument);
  EXPECT_THROW(PeriodicTimer(1ms, 1ms), std::invalid_argument);
  EXPECT_EQ(PeriodicTimer(1ms).spin(), 0ns);
  EXPECT_EQ(PeriodicTimer(1ms, 1ms - 1ns).spin(), 1ms - 1ns);
}

// Behaviour only, no timing bounds: deadlines advance by whole periods (one more per missed
// period), and no wait returns before its deadline.
// Without and with the spin tail (most of the period spun, so a wait that returned after its
// sleep, before the deadline, would show as a negative latency).
class PeriodicTimerWithSpin : public ::testing::TestWithParam<nanoseconds> {};

TEST_P(PeriodicTimerWithSpin, WakesOnAdvancingDeadlines) {
  PeriodicTimer timer(1ms, GetParam());
  EXPECT_EQ(timer.period(), 1ms);
  const Time before_start = MonotonicClock::now();
  timer.start();
  std::vector<TimerTick> ticks;
  for (int i = 0; i < 20; ++i) ticks.push_back(timer.wait());

  EXPECT_GT(ticks.front().deadline, before_start);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    EXPECT_GE(ticks[i].latency, 0ns) << "tick " << i;
    EXPECT_EQ(ticks[i].overran(), ticks[i].missed_periods > 0);
    if (i > 0) {
      EXPECT_EQ(ticks[i].deadline - ticks[i - 1].deadline, (1 + ticks[i - 1].missed_periods) * 1ms);
    }
  }
}

std::atomic<int> signals_seen{0};
void count_signal(int) { signals_seen.fetch_add(1, std::memory_order_relaxed); }

// Signals interrupt clock_nanosleep with EINTR; the wait must go back to sleep until its deadline.
TEST_P(PeriodicTimerWithSpin, SignalsDoNotEndTheWaitEarly) {
  struct sigaction action {};
  action.sa_handler = count_signal;  // no SA_RESTART: the sleep is interrupted
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  ASSERT_EQ(sigaction(SIGUSR1, &action, &previous), 0);

  const pthread_t sleeper = pthread_self();
  std::atomic<bool> done{false};
  std::thread interrupter([&] {
    while (!done.load()) {
      pthread_kill(sleeper, SIGUSR1);
      std::this_thread::sleep_for(1ms);
    }
  });
  PeriodicTimer timer(20ms, GetParam() * 10);
  timer.start();
  std::vector<TimerTick> ticks;
  for (int i = 0; i < 3; ++i) ticks.push_back(timer.wait());
  done = true;
  interrupter.join();
  sigaction(SIGUSR1, &previous, nullptr);

  EXPECT_GT(signals_seen.load(), 0);
  for (const TimerTick& tick : ticks) EXPECT_GE(tick.latency, 0ns);
}

INSTANTIATE_TEST_SUITE_P(NoTailAndATail, PeriodicTimerWithSpin, ::testing::Values(0ns, 900us));

}  // namespace
}  // namespace jointd
