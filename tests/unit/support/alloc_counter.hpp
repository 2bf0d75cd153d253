#pragma once
// Proof that a piece of code does not allocate: linking jointd_alloc_counter replaces the global
// operator new and delete (every variant: plain, array, nothrow, aligned, sized) with versions
// that count, per thread, the calls made between start_counting_allocations() and
// stop_counting_allocations(). Allocations of other threads, and outside the window, are not
// counted. The replacements forward to malloc / free, so behaviour is otherwise unchanged.
//
//   start_counting_allocations();
//   ring.try_push(record);
//   const AllocationCounts counts = stop_counting_allocations();
//   EXPECT_EQ(counts.allocations, 0u);
//
// Do not put test assertions inside the window: a failing assertion allocates its message.
// malloc called directly is not seen; only operator new / delete are.

#include <cstddef>

namespace jointd::testing {

struct AllocationCounts {
  std::size_t allocations = 0;    ///< operator new calls, of any variant
  std::size_t deallocations = 0;  ///< operator delete calls with a non-null pointer
};

/// Starts (or restarts from zero) counting on the calling thread.
void start_counting_allocations() noexcept;
/// Stops counting on the calling thread and returns the counts since the start.
AllocationCounts stop_counting_allocations() noexcept;

}  // namespace jointd::testing
