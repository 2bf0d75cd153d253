#include "loop/overrun_policy.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace jointd {

std::string_view to_string(OverrunFault fault) noexcept {
  switch (fault) {
    case OverrunFault::none: return "none";
    case OverrunFault::consecutive: return "consecutive overruns";
    case OverrunFault::window: return "too many overruns in window";
  }
  return "unknown";
}

OverrunPolicy::OverrunPolicy(const OverrunLimits& limits) : limits_(limits) {
  if (limits.window_ticks < 1 || limits.window_ticks > kMaxWindowTicks)
    throw std::invalid_argument("overrun window_ticks must be in 1.." + std::to_string(kMaxWindowTicks) + ", got " +
                                std::to_string(limits.window_ticks));
  if (limits.max_in_window > limits.window_ticks)
    throw std::invalid_argument("overrun max_in_window (" + std::to_string(limits.max_in_window) +
                                ") cannot exceed window_ticks (" + std::to_string(limits.window_ticks) +
                                "): the limit could never trip");
}

OverrunFault OverrunPolicy::record(bool overran) noexcept {
  std::uint64_t& word = window_[next_slot_ / kWordBits];
  const std::uint64_t bit = std::uint64_t{1} << (next_slot_ % kWordBits);
  if ((word & bit) != 0) --in_window_;
  if (overran) {
    word |= bit;
    ++in_window_;
    if (consecutive_ != std::numeric_limits<std::uint32_t>::max()) ++consecutive_;  // saturate, never wrap
  } else {
    word &= ~bit;
    consecutive_ = 0;
  }
  next_slot_ = next_slot_ + 1 == limits_.window_ticks ? 0 : next_slot_ + 1;

  if (fault_ == OverrunFault::none) {
    if (limits_.max_consecutive != 0 && consecutive_ >= limits_.max_consecutive)
      fault_ = OverrunFault::consecutive;
    else if (limits_.max_in_window != 0 && in_window_ >= limits_.max_in_window)
      fault_ = OverrunFault::window;
  }
  return fault_;
}

void OverrunPolicy::reset() noexcept {
  window_.fill(0);
  next_slot_ = 0;
  consecutive_ = 0;
  in_window_ = 0;
  fault_ = OverrunFault::none;
}

}  // namespace jointd
