// A made-up file for the ctest lint.check_finds_a_planted_finding (tests/lint/CMakeLists.txt): a
// string copied per iteration, which .clang-tidy's performance-for-range-copy reports as an error.
// Not built.
#include <cstddef>
#include <string>
#include <vector>

std::size_t total_length(const std::vector<std::string>& names) {
  std::size_t n = 0;
  for (const auto name : names) n += name.size();
  return n;
}
