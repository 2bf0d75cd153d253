#pragma once
// Turns timer overruns into a fault. Two independent limits, either of which trips:
// - consecutive: `max_consecutive` ticks in a row overran (a loop that cannot keep up);
// - window: at least `max_in_window` of the last `window_ticks` ticks overran (a loop that keeps
//   missing, with good ticks in between).
// Once tripped the policy stays tripped (the loop goes to its safe stop) until reset().
//
// Construction validates the limits and may throw (start-up). Everything else is pure, O(1),
// noexcept and allocation-free: record() is called by the RT loop once per tick.

#include <array>
#include <cstdint>
#include <string_view>

namespace jointd {

struct OverrunLimits {
  std::uint32_t max_consecutive = 3;  ///< consecutive overrun ticks that trip; 0 disables
  std::uint32_t max_in_window = 10;   ///< overrun ticks within the window that trip; 0 disables
  std::uint32_t window_ticks = 1000;  ///< the window's length, 1..OverrunPolicy::kMaxWindowTicks
};

enum class OverrunFault : std::uint8_t { none, consecutive, window };

std::string_view to_string(OverrunFault fault) noexcept;

class OverrunPolicy {
 public:
  static constexpr std::uint32_t kMaxWindowTicks = 1024;

  /// Throws std::invalid_argument unless 1 ≤ window_ticks ≤ kMaxWindowTicks and
  /// max_in_window ≤ window_ticks.
  explicit OverrunPolicy(const OverrunLimits& limits);

  /// Accounts one tick (overran = the timer reported missed periods). Returns the fault, which
  /// stays set once tripped: the first limit reached, consecutive before window if both at once.
  OverrunFault record(bool overran) noexcept;

  OverrunFault fault() const noexcept { return fault_; }
  std::uint32_t consecutive_overruns() const noexcept { return consecutive_; }
  std::uint32_t overruns_in_window() const noexcept { return in_window_; }

  /// Clears the fault and the history, as if freshly constructed.
  void reset() noexcept;

 private:
  static constexpr std::uint32_t kWordBits = 64;

  OverrunLimits limits_;
  std::array<std::uint64_t, kMaxWindowTicks / kWordBits> window_{};  // bit i: tick at slot i overran
  std::uint32_t next_slot_ = 0;  // the oldest tick's slot, overwritten by the next record()
  std::uint32_t consecutive_ = 0;
  std::uint32_t in_window_ = 0;
  OverrunFault fault_ = OverrunFault::none;
};

}  // namespace jointd
