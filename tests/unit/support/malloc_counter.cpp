#include "support/malloc_counter.hpp"

#include <cerrno>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define JOINTD_MALLOC_COUNTER_OFF 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define JOINTD_MALLOC_COUNTER_OFF 1
#endif
#endif

namespace jointd::test {
namespace {
constinit thread_local bool counting = false;
constinit thread_local std::size_t count = 0;
}  // namespace

#ifdef JOINTD_MALLOC_COUNTER_OFF
bool malloc_counting_available() noexcept { return false; }
#else
bool malloc_counting_available() noexcept { return true; }
#endif

void start_counting_mallocs() noexcept {
  count = 0;
  counting = true;
}

std::size_t stop_counting_mallocs() noexcept {
  counting = false;
  return count;
}

void note_malloc() noexcept {
  if (counting) ++count;
}

}  // namespace jointd::test

#ifndef JOINTD_MALLOC_COUNTER_OFF
// glibc's own implementations, which its malloc, calloc, ... are aliases of (reserved names:
// they are glibc's, declared here because its headers do not).
extern "C" {
// NOLINTBEGIN(bugprone-reserved-identifier)
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
// NOLINTEND(bugprone-reserved-identifier)

void* malloc(std::size_t bytes) {
  jointd::test::note_malloc();
  return __libc_malloc(bytes);
}
void* calloc(std::size_t n, std::size_t bytes) {
  jointd::test::note_malloc();
  return __libc_calloc(n, bytes);
}
void* realloc(void* p, std::size_t bytes) {
  jointd::test::note_malloc();
  return __libc_realloc(p, bytes);
}
void* memalign(std::size_t alignment, std::size_t bytes) {
  jointd::test::note_malloc();
  return __libc_memalign(alignment, bytes);
}
void* aligned_alloc(std::size_t alignment, std::size_t bytes) {
  jointd::test::note_malloc();
  return __libc_memalign(alignment, bytes);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t bytes) {
  jointd::test::note_malloc();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, bytes);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif
