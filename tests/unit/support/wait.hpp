#pragma once
// Bounded waits for tests: a test that waits for something that never comes (a loop that ended
// early, a lost record, a state never reached) must fail with a message, not hang the suite;
// ctest's TIMEOUT (tests/CMakeLists.txt) is only the backstop.

#include <chrono>
#include <thread>

namespace jointd::test {

/// Generous for anything the tests wait for (milliseconds normally), short of ctest's TIMEOUT.
inline constexpr std::chrono::seconds kWaitLimit{20};

/// True as soon as done() is; false if it still is not after `limit`. Spins with yield (the
/// waits are short and some are for a real-time thread's progress).
template <typename Done>
[[nodiscard]] bool eventually(Done done, std::chrono::nanoseconds limit = kWaitLimit) {
  const auto give_up = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return done();
    std::this_thread::yield();
  }
  return true;
}

}  // namespace jointd::test
