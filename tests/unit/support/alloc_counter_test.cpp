#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "support/wait.hpp"

namespace jointd::test {
namespace {

// Keeps the optimiser from removing a new/delete pair (which C++14 allows it to elide).
template <typename T>
T* escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
  return p;
}

TEST(AllocCounter, CountsEveryVariantOfNewAndDelete) {
  struct alignas(64) Aligned {
    char bytes[64];
  };
  start_counting_allocations();
  delete escape(new int(1));
  delete[] escape(new int[4]);
  delete escape(new (std::nothrow) int(2));
  delete[] escape(new (std::nothrow) int[4]);
  delete escape(new Aligned);
  delete[] escape(new Aligned[2]);
  delete escape(new (std::nothrow) Aligned);
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 7u);
  EXPECT_EQ(counts.deallocations, 7u);
}

TEST(AllocCounter, CountsLibraryAllocations) {
  start_counting_allocations();
  std::vector<int> numbers;
  numbers.push_back(1);
  const std::string text(100, 'x');
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 2u);
}

TEST(AllocCounter, CountsOnlyInsideTheWindow) {
  int* before = escape(new int(1));
  start_counting_allocations();
  delete before;  // freeing is counted, even of memory allocated earlier
  const AllocationCounts counts = stop_counting_allocations();
  delete escape(new int(2));
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 1u);
  EXPECT_EQ(stop_counting_allocations().allocations, 0u);
}

TEST(AllocCounter, RestartingStartsFromZero) {
  start_counting_allocations();
  delete escape(new int(1));
  start_counting_allocations();
  const AllocationCounts counts = stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
}

TEST(AllocCounter, IgnoresOtherThreads) {
  std::atomic<int> phase{0};  // 1: allocate now, 2: done
  std::thread other([&] {
    EXPECT_TRUE(eventually([&] { return phase.load() == 1; }));
    for (int i = 0; i < 10; ++i) delete escape(new int(i));
    phase = 2;
  });
  start_counting_allocations();
  phase = 1;
  EXPECT_TRUE(eventually([&] { return phase.load() == 2; }));
  const AllocationCounts counts = stop_counting_allocations();
  other.join();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
}

}  // namespace
}  // namespace jointd::test
