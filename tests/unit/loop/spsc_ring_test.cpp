#include "loop/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "support/wait.hpp"

namespace jointd {
namespace {

std::vector<int> pop_all(SpscRing<int>& ring) {
  std::vector<int> out;
  while (const auto record = ring.try_pop()) out.push_back(*record);
  return out;
}

TEST(SpscRing, PopsInPushOrder) {
  SpscRing<int> ring(8);
  for (int i = 1; i <= 5; ++i) ASSERT_TRUE(ring.try_push(i));
  EXPECT_EQ(pop_all(ring), (std::vector<int>{1, 2, 3, 4, 5}));
}

TEST(SpscRing, EmptyRingPopsNothing) {
  SpscRing<int> ring(4);
  EXPECT_FALSE(ring.try_pop());
  ASSERT_TRUE(ring.try_push(7));
  EXPECT_EQ(ring.try_pop(), 7);
  EXPECT_FALSE(ring.try_pop());
}

TEST(SpscRing, FullRingRejectsPushUntilAPop) {
  SpscRing<int> ring(3);
  EXPECT_EQ(ring.capacity(), 3u);
  EXPECT_TRUE(ring.try_push(1));
  EXPECT_TRUE(ring.try_push(2));
  EXPECT_TRUE(ring.try_push(3));
  EXPECT_FALSE(ring.try_push(4));
  EXPECT_EQ(ring.try_pop(), 1);
  EXPECT_TRUE(ring.try_push(5));
  EXPECT_FALSE(ring.try_push(6));
  EXPECT_EQ(pop_all(ring), (std::vector<int>{2, 3, 5}));
}

TEST(SpscRing, CapacityOneHoldsOneRecord) {
  SpscRing<int> ring(1);
  EXPECT_TRUE(ring.try_push(1));
  EXPECT_FALSE(ring.try_push(2));
  EXPECT_EQ(ring.try_pop(), 1);
  EXPECT_TRUE(ring.try_push(3));
  EXPECT_EQ(ring.try_pop(), 3);
}

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<int> ring(3);
  int next_in = 0;
  int next_out = 0;
  // Two in, two out, with a capacity that is not a divisor of the traffic: every slot is used
  // at every phase of the indices.
  for (int round = 0; round < 100; ++round) {
    ASSERT_TRUE(ring.try_push(next_in++));
    ASSERT_TRUE(ring.try_push(next_in++));
    ASSERT_EQ(ring.try_pop(), next_out++);
    ASSERT_EQ(ring.try_pop(), next_out++);
  }
  EXPECT_FALSE(ring.try_pop());
}

TEST(SpscRing, DrainHandsOverEverythingInOrder) {
  SpscRing<int> ring(4);
  EXPECT_EQ(ring.drain([](int) { FAIL() << "empty ring drained a record"; }), 0u);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(ring.try_push(i));
  std::vector<int> seen;
  EXPECT_EQ(ring.drain([&](int record) { seen.push_back(record); }), 4u);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_FALSE(ring.try_pop());
  EXPECT_TRUE(ring.try_push(9));  // the drained slots are free again
}

TEST(SpscRing, DrainKeepsTheRecordWhoseSinkThrew) {
  SpscRing<int> ring(4);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(ring.try_push(i));
  std::vector<int> seen;
  EXPECT_THROW(ring.drain([&](int record) {
    if (record == 1) throw std::runtime_error("disk full");
    seen.push_back(record);
  }),
               std::runtime_error);
  EXPECT_EQ(seen, (std::vector<int>{0}));
  EXPECT_EQ(pop_all(ring), (std::vector<int>{1, 2}));
}

TEST(SpscRing, RejectsZeroCapacity) { EXPECT_THROW(SpscRing<int>(0), std::invalid_argument); }

TEST(SpscRing, CopiesWholeRecords) {
  struct Sample {
    std::uint64_t tick;
    std::array<double, 8> torque_nm;
  };
  SpscRing<Sample> ring(2);
  Sample in{42, {}};
  for (std::size_t j = 0; j < in.torque_nm.size(); ++j) in.torque_nm[j] = 0.5 * static_cast<double>(j);
  ASSERT_TRUE(ring.try_push(in));
  const auto out = ring.try_pop();
  ASSERT_TRUE(out);
  EXPECT_EQ(out->tick, 42u);
  EXPECT_EQ(out->torque_nm, in.torque_nm);
}

// A producer and a consumer thread on a small ring, so that it is full and empty often. Every
// record carries its sequence number twice: a torn or stale read would break the pair.
TEST(SpscRing, TwoThreadsDeliverEveryRecordOnceInOrder) {
  struct Record {
    std::uint64_t sequence;
    std::uint64_t complement;
  };
  constexpr std::uint64_t kRecords = 200'000;
  SpscRing<Record> ring(16);

  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kRecords; ++i)
      if (!test::eventually([&] { return ring.try_push(Record{i, ~i}); })) return;  // the consumer gave up
  });

  std::uint64_t expected = 0;
  std::uint64_t mismatches = 0;
  while (expected < kRecords) {
    std::optional<Record> record;
    if (!test::eventually([&] { return (record = ring.try_pop()).has_value(); })) break;  // a record was lost
    if (record->sequence != expected || record->complement != ~expected) ++mismatches;
    expected = record->sequence + 1;
  }
  producer.join();

  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(expected, kRecords);
  EXPECT_FALSE(ring.try_pop());
}

}  // namespace
}  // namespace jointd
