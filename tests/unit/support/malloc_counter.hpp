#pragma once
// Proof that code does not allocate, at the level of malloc: linking jointd_malloc_counter
// interposes malloc, calloc, realloc, memalign, posix_memalign and aligned_alloc (forwarding to
// glibc's own) and counts, per thread, the calls between start_counting_mallocs() and
// stop_counting_mallocs(). It sees what operator new counting (alloc_counter.hpp) cannot:
// Eigen's and other C++ libraries' direct calls to malloc. Under a sanitizer, which owns malloc
// itself, nothing is interposed and malloc_counting_available() is false.

#include <cstddef>

namespace jointd::test {

bool malloc_counting_available() noexcept;
void start_counting_mallocs() noexcept;
/// The number of allocating calls since the start, on the calling thread.
std::size_t stop_counting_mallocs() noexcept;

}  // namespace jointd::test
