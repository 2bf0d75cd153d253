#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <string>
#include <thread>
#include <vector>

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
  std::size_t allocations = 0;
  std::size_t deallocations = 0;
  {
    const AllocationCounter counter;
    delete escape(new int(1));
    delete[] escape(new int[4]);
    delete escape(new (std::nothrow) int(2));
    delete[] escape(new (std::nothrow) int[4]);
    delete escape(new Aligned);
    delete[] escape(new Aligned[2]);
    delete escape(new (std::nothrow) Aligned);
    allocations = counter.allocations();
    deallocations = counter.deallocations();
  }
  EXPECT_EQ(allocations, 7u);
  EXPECT_EQ(deallocations, 7u);
}

TEST(AllocCounter, CountsLibraryAllocations) {
  const AllocationCounter counter;
  std::vector<int> numbers;
  numbers.push_back(1);
  const std::string text(100, 'x');
  EXPECT_EQ(counter.allocations(), 2u);
}

TEST(AllocCounter, CountsOnlyDuringItsLifetime) {
  int* before = escape(new int(1));
  std::size_t allocations = 0;
  std::size_t deallocations = 0;
  {
    const AllocationCounter counter;
    delete before;  // freeing is counted, even of memory allocated earlier
    allocations = counter.allocations();
    deallocations = counter.deallocations();
  }
  delete escape(new int(2));
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(deallocations, 1u);
}

TEST(AllocCounter, ANewCounterStartsFromZero) {
  {
    const AllocationCounter first;
    delete escape(new int(1));
  }
  const AllocationCounter second;
  EXPECT_EQ(second.allocations(), 0u);
  EXPECT_EQ(second.deallocations(), 0u);
}

TEST(AllocCounter, IgnoresOtherThreads) {
  std::atomic<int> phase{0};  // 1: allocate now, 2: done
  std::thread other([&] {
    while (phase.load() != 1) std::this_thread::yield();
    for (int i = 0; i < 10; ++i) delete escape(new int(i));
    phase = 2;
  });
  std::size_t allocations = 0;
  {
    const AllocationCounter counter;
    phase = 1;
    while (phase.load() != 2) std::this_thread::yield();
    allocations = counter.allocations() + counter.deallocations();
  }
  other.join();
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace jointd::test
