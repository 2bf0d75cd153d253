// The loop's statistics drain (loop/stats_drain.hpp): a reader's hold never makes one account()
// apply the whole backlog, and a reader always sees every tick accounted before it.

#include "loop/stats_drain.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace jointd {
namespace {

LoopTickRecord tick_record(double error_rad) {
  LoopTickRecord r;
  r.tick = true;
  r.compute_ns = 1000;
  r.tracked = 1;
  r.error_rad[0] = error_rad;
  return r;
}

// A reader on another thread holds the statistics until released.
class HoldingReader {
 public:
  explicit HoldingReader(const StatsDrain& drain)
      : thread_([&drain, this] {
          drain.read([this](const LoopStats&) {
            holding_.store(true);
            while (!release_.load()) std::this_thread::yield();
          });
        }) {
    while (!holding_.load()) std::this_thread::yield();
  }
  ~HoldingReader() {
    release_.store(true);
    thread_.join();
  }

 private:
  std::atomic<bool> holding_{false};
  std::atomic<bool> release_{false};
  std::thread thread_;
};

TEST(StatsDrain, AppliesEachTickAtOnceWhenNobodyReads) {
  StatsDrain drain({1.0});
  for (int k = 0; k < 10; ++k) {
    LoopTickRecord r = tick_record(0.001 * k);
    EXPECT_EQ(drain.account(r), 1u);
    EXPECT_FALSE(r.tick);  // handed over and cleared
  }
  drain.read([](const LoopStats& st) {
    EXPECT_EQ(st.cycles, 10u);
    EXPECT_EQ(st.tracking[0].count(), 10u);
    EXPECT_EQ(st.theta_max_rad, std::vector<double>{1.0});
  });
}

TEST(StatsDrain, AfterAReaderHeldThemTheBacklogIsAppliedAFewRecordsPerTick) {
  StatsDrain drain({1.0});
  const std::size_t backlog = StatsDrain::kRingRecords - 1;
  {
    const HoldingReader reader(drain);
    for (std::size_t k = 0; k < backlog; ++k) {
      LoopTickRecord r = tick_record(0.0);
      ASSERT_EQ(drain.account(r), 0u);  // the reader has them: nothing applied
    }
  }
  std::size_t ticks = 0, applied = 0, most = 0;
  while (applied < backlog + ticks) {
    LoopTickRecord r = tick_record(0.0);
    const std::size_t n = drain.account(r);
    ++ticks;
    applied += n;
    most = std::max(most, n);
    ASSERT_LT(ticks, backlog);
  }
  EXPECT_EQ(most, StatsDrain::kMaxAppliedPerTick);
  EXPECT_LE(ticks, backlog / (StatsDrain::kMaxAppliedPerTick - 1) + 2);  // worked off within ~66 ticks
  drain.read([&](const LoopStats& st) {
    EXPECT_EQ(st.cycles, backlog + ticks);
    EXPECT_EQ(st.ticks_unrecorded, 0u);
  });
}

TEST(StatsDrain, AReaderSeesEveryTickAccountedBeforeIt) {
  StatsDrain drain({1.0}, 1);  // one record per tick: a backlog stays
  {
    const HoldingReader reader(drain);
    for (int k = 0; k < 100; ++k) {
      LoopTickRecord r = tick_record(0.0);
      drain.account(r);
    }
  }
  drain.read([](const LoopStats& st) { EXPECT_EQ(st.cycles, 100u); });
}

TEST(StatsDrain, TicksBeyondTheRingWhileAReaderHoldsAreCountedUnrecorded) {
  StatsDrain drain({1.0});
  {
    const HoldingReader reader(drain);
    for (std::size_t k = 0; k < StatsDrain::kRingRecords + 10; ++k) {
      LoopTickRecord r = tick_record(0.0);
      drain.account(r);
    }
  }
  for (int k = 0; k < 2; ++k) {  // the first finds the ring still full; the second carries the count
    LoopTickRecord r = tick_record(0.0);
    drain.account(r);
  }
  drain.read([](const LoopStats& st) {
    EXPECT_GE(st.ticks_unrecorded, 10u);
    EXPECT_EQ(st.cycles + st.ticks_unrecorded, StatsDrain::kRingRecords + 12);  // every tick, applied or counted
  });
}

}  // namespace
}  // namespace jointd
