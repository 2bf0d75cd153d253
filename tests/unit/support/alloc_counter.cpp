#include "support/alloc_counter.hpp"

#include <algorithm>
#include <cstdlib>
#include <new>

namespace jointd::testing {

namespace {

// constinit: no lazy TLS initialiser runs on first use, so using them cannot allocate.
constinit thread_local bool counting = false;
constinit thread_local AllocationCounts counts;

void* allocate(std::size_t bytes) {
  if (counting) ++counts.allocations;
  // operator new(0) must return a unique pointer; malloc(0) may return null.
  for (;;) {
    if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void* allocate_aligned(std::size_t bytes, std::align_val_t alignment) {
  if (counting) ++counts.allocations;
  // posix_memalign wants at least pointer alignment; operator new may be asked for less.
  const std::size_t align = std::max(static_cast<std::size_t>(alignment), sizeof(void*));
  for (;;) {
    void* p = nullptr;
    if (posix_memalign(&p, align, bytes == 0 ? 1 : bytes) == 0) return p;
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

template <typename Allocate, typename... Args>
void* allocate_nothrow(Allocate allocate_or_throw, Args... args) noexcept {
  try {
    return allocate_or_throw(args...);
  } catch (...) {
    return nullptr;
  }
}

void deallocate(void* p) noexcept {
  if (p == nullptr) return;
  if (counting) ++counts.deallocations;
  std::free(p);
}

}  // namespace

void start_counting_allocations() noexcept {
  counts = {};
  counting = true;
}

AllocationCounts stop_counting_allocations() noexcept {
  counting = false;
  return counts;
}

}  // namespace jointd::testing

using jointd::testing::allocate;
using jointd::testing::allocate_aligned;
using jointd::testing::allocate_nothrow;
using jointd::testing::deallocate;

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept { return allocate_nothrow(allocate, bytes); }
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept { return allocate_nothrow(allocate, bytes); }
void* operator new(std::size_t bytes, std::align_val_t alignment) { return allocate_aligned(bytes, alignment); }
void* operator new[](std::size_t bytes, std::align_val_t alignment) { return allocate_aligned(bytes, alignment); }
void* operator new(std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_nothrow(allocate_aligned, bytes, alignment);
}
void* operator new[](std::size_t bytes, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return allocate_nothrow(allocate_aligned, bytes, alignment);
}

void operator delete(void* p) noexcept { deallocate(p); }
void operator delete[](void* p) noexcept { deallocate(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { deallocate(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { deallocate(p); }
void operator delete(void* p, std::size_t) noexcept { deallocate(p); }
void operator delete[](void* p, std::size_t) noexcept { deallocate(p); }
void operator delete(void* p, std::align_val_t) noexcept { deallocate(p); }
void operator delete[](void* p, std::align_val_t) noexcept { deallocate(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { deallocate(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { deallocate(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { deallocate(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { deallocate(p); }
