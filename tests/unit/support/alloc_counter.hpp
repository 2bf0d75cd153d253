#pragma once
// Proof that a piece of code does not allocate: linking jointd_alloc_counter replaces the global
// operator new and delete (every variant: plain, array, nothrow, aligned, sized) with versions
// that count, per thread, the calls made while an AllocationCounter of that thread is alive.
// Other threads' allocations, and those before or after its lifetime, are not counted. The
// replacements forward to malloc / free, so behaviour is otherwise unchanged.
//
//   {
//     test::AllocationCounter counter;
//     ring.try_push(record);
//     EXPECT_EQ(counter.allocations(), 0u);  // read before the assertion allocates its message
//   }
//
// One counter per thread at a time; read it on the thread that created it. malloc called
// directly is not seen, only operator new / delete.

#include <cstddef>

namespace jointd::test {

class AllocationCounter {
 public:
  /// Starts counting on the calling thread, from zero.
  AllocationCounter() noexcept;
  /// Stops counting.
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  /// operator new calls of any variant so far.
  std::size_t allocations() const noexcept;
  /// operator delete calls with a non-null pointer so far.
  std::size_t deallocations() const noexcept;
};

}  // namespace jointd::test
