// The malloc counter sees direct malloc calls (Eigen's) and nothing outside its window.

#include "support/malloc_counter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>

namespace jointd::test {
namespace {

TEST(MallocCounter, CountsDirectMallocAndEigenButNotOutsideTheWindow) {
  if (!malloc_counting_available()) GTEST_SKIP() << "a sanitizer owns malloc";
  // Through a volatile pointer: the compiler may drop a malloc whose memory is only freed.
  void* (*volatile allocate)(std::size_t) = std::malloc;
  void* before = allocate(16);
  start_counting_mallocs();
  void* p = allocate(32);
  Eigen::VectorXd v(100);
  const std::size_t counted = stop_counting_mallocs();
  void* after = allocate(16);
  std::free(before);
  std::free(p);
  std::free(after);
  EXPECT_EQ(counted, 2u);
  EXPECT_EQ(v.size(), 100);
}

}  // namespace
}  // namespace jointd::test
