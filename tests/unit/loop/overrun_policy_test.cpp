#include "loop/overrun_policy.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <random>
#include <stdexcept>
#include <vector>

namespace jointd {
namespace {

// The policy's rule written the obvious way, with the window as a queue.
class ReferencePolicy {
 public:
  explicit ReferencePolicy(OverrunLimits limits) : limits_(limits) {}

  OverrunFault record(bool overran) {
    window_.push_back(overran);
    if (window_.size() > limits_.window_ticks) window_.pop_front();
    consecutive_ = overran ? consecutive_ + 1 : 0;
    in_window_ = 0;
    for (const bool o : window_) in_window_ += o ? 1u : 0u;
    if (fault_ == OverrunFault::none) {
      if (limits_.max_consecutive > 0 && consecutive_ >= limits_.max_consecutive)
        fault_ = OverrunFault::consecutive;
      else if (limits_.max_in_window > 0 && in_window_ >= limits_.max_in_window)
        fault_ = OverrunFault::window;
    }
    return fault_;
  }

  std::uint32_t consecutive() const { return consecutive_; }
  std::uint32_t in_window() const { return in_window_; }

 private:
  OverrunLimits limits_;
  std::deque<bool> window_;
  std::uint32_t consecutive_ = 0;
  std::uint32_t in_window_ = 0;
  OverrunFault fault_ = OverrunFault::none;
};

std::vector<OverrunFault> run(OverrunPolicy& policy, const std::vector<bool>& ticks) {
  std::vector<OverrunFault> faults;
  for (const bool overran : ticks) faults.push_back(policy.record(overran));
  return faults;
}

constexpr auto N = OverrunFault::none;
constexpr auto C = OverrunFault::consecutive;
constexpr auto W = OverrunFault::window;

TEST(OverrunPolicy, TripsOnConsecutiveOverruns) {
  OverrunPolicy policy({.max_consecutive = 3, .max_in_window = 0, .window_ticks = 10});
  EXPECT_EQ(run(policy, {true, true, false, true, true, true, false}), (std::vector{N, N, N, N, N, C, C}));
  EXPECT_EQ(policy.fault(), C);
}

TEST(OverrunPolicy, TripsOnOverrunsWithinTheWindow) {
  OverrunPolicy policy({.max_consecutive = 0, .max_in_window = 3, .window_ticks = 5});
  // The first overrun has left the five-tick window when the third arrives; the fourth trips.
  EXPECT_EQ(run(policy, {true, false, false, false, true, false, true, false, true}),
            (std::vector{N, N, N, N, N, N, N, N, W}));
  EXPECT_EQ(policy.overruns_in_window(), 3u);
}

TEST(OverrunPolicy, ConsecutiveWinsWhenBothTripTogether) {
  OverrunPolicy policy({.max_consecutive = 2, .max_in_window = 2, .window_ticks = 4});
  EXPECT_EQ(run(policy, {true, true}), (std::vector{N, C}));
}

TEST(OverrunPolicy, StaysTrippedUntilReset) {
  OverrunPolicy policy({.max_consecutive = 1, .max_in_window = 0, .window_ticks = 1});
  EXPECT_EQ(policy.record(true), C);
  EXPECT_EQ(run(policy, {false, false, false}), (std::vector{C, C, C}));
  policy.reset();
  EXPECT_EQ(policy.fault(), N);
  EXPECT_EQ(policy.consecutive_overruns(), 0u);
  EXPECT_EQ(policy.overruns_in_window(), 0u);
  EXPECT_EQ(policy.record(false), N);
  EXPECT_EQ(policy.record(true), C);
}

TEST(OverrunPolicy, DisabledLimitsNeverTrip) {
  OverrunPolicy policy({.max_consecutive = 0, .max_in_window = 0, .window_ticks = 8});
  for (int i = 0; i < 100; ++i) ASSERT_EQ(policy.record(true), N);
  EXPECT_EQ(policy.consecutive_overruns(), 100u);
  EXPECT_EQ(policy.overruns_in_window(), 8u);
}

TEST(OverrunPolicy, RejectsLimitsThatCannotWork) {
  EXPECT_THROW(OverrunPolicy({.max_consecutive = 3, .max_in_window = 0, .window_ticks = 0}), std::invalid_argument);
  EXPECT_THROW(OverrunPolicy({.max_consecutive = 3, .max_in_window = 0, .window_ticks = 1025}), std::invalid_argument);
  EXPECT_THROW(OverrunPolicy({.max_consecutive = 3, .max_in_window = 6, .window_ticks = 5}), std::invalid_argument);
  EXPECT_NO_THROW(OverrunPolicy({.max_consecutive = 0, .max_in_window = 1024, .window_ticks = 1024}));
}

TEST(OverrunPolicy, MatchesTheReferenceOnEveryShortPattern) {
  for (std::uint32_t window = 1; window <= 5; ++window) {
    for (std::uint32_t in_window = 0; in_window <= window; ++in_window) {
      for (std::uint32_t consecutive = 0; consecutive <= 4; ++consecutive) {
        const OverrunLimits limits{consecutive, in_window, window};
        for (unsigned pattern = 0; pattern < (1u << 10); ++pattern) {
          OverrunPolicy policy(limits);
          ReferencePolicy reference(limits);
          for (int bit = 0; bit < 10; ++bit) {
            const bool overran = ((pattern >> bit) & 1u) != 0;
            ASSERT_EQ(policy.record(overran), reference.record(overran))
                << "window " << window << " in_window " << in_window << " consecutive " << consecutive << " pattern "
                << pattern << " tick " << bit;
            ASSERT_EQ(policy.overruns_in_window(), reference.in_window());
          }
        }
      }
    }
  }
}

// Long random runs with windows around the 64-bit word boundaries of the bit window.
TEST(OverrunPolicy, MatchesTheReferenceOnLongRandomRuns) {
  std::mt19937 random(20261213);
  for (const std::uint32_t window : {63u, 64u, 65u, 100u, 1000u, 1024u}) {
    for (const double overrun_probability : {0.05, 0.3}) {
      const OverrunLimits limits{0, window / 4, window};
      OverrunPolicy policy(limits);
      ReferencePolicy reference(limits);
      std::bernoulli_distribution overruns(overrun_probability);
      for (int tick = 0; tick < 5000; ++tick) {
        const bool overran = overruns(random);
        ASSERT_EQ(policy.record(overran), reference.record(overran)) << "window " << window << " tick " << tick;
        ASSERT_EQ(policy.overruns_in_window(), reference.in_window()) << "window " << window << " tick " << tick;
        ASSERT_EQ(policy.consecutive_overruns(), reference.consecutive()) << "window " << window << " tick " << tick;
      }
    }
  }
}

TEST(OverrunPolicy, NamesItsFaults) {
  EXPECT_EQ(to_string(OverrunFault::none), "none");
  EXPECT_EQ(to_string(OverrunFault::consecutive), "consecutive overruns");
  EXPECT_EQ(to_string(OverrunFault::window), "too many overruns in window");
}

}  // namespace
}  // namespace jointd
