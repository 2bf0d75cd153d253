// The seqlock (loop/seqlock.hpp): a reader never sees a value mixed from two publishes, while a
// writer publishes as fast as it can; run under ThreadSanitizer it must show no data race.
#include "loop/seqlock.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

namespace jointd {
namespace {

struct Wide {
  std::uint64_t sequence;
  std::array<double, 30> copies;  // each = sequence: a torn read shows as a mismatch
};

TEST(Seqlock, StartsWithTheDefaultValue) {
  Seqlock<Wide> lock;
  const std::optional<Wide> w = lock.read();
  ASSERT_TRUE(w);
  EXPECT_EQ(w->sequence, 0u);
  EXPECT_EQ(lock.published(), 1u);
}

TEST(Seqlock, AReaderSeesOnlyWholeValuesWhileTheWriterPublishes) {
  Seqlock<Wide> lock;
  std::atomic<bool> done{false};
  std::jthread writer([&] {
    Wide w{};
    for (std::uint64_t i = 1; i <= 200'000; ++i) {
      w.sequence = i;
      w.copies.fill(static_cast<double>(i));
      lock.publish(w);
    }
    done.store(true);
  });
  std::uint64_t last = 0, reads = 0;
  while (!done.load()) {
    const std::optional<Wide> w = lock.read();
    if (!w) continue;
    ++reads;
    for (double c : w->copies) ASSERT_EQ(c, static_cast<double>(w->sequence)) << "a torn read";
    ASSERT_GE(w->sequence, last);  // never older than one read before
    last = w->sequence;
  }
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(lock.read()->sequence, 200'000u);
}

}  // namespace
}  // namespace jointd
