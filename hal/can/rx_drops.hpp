#pragma once
// The frames the kernel dropped for a socket, its receive queue full, tick by tick:
// SocketStats::rx_dropped is the socket's running count (SO_RXQ_OVFL, a u32 that wraps, as of
// the last record received); each tick takes the difference since the tick before. Real-time:
// noexcept, allocation-free.

#include <cstdint>

namespace jointd::can {

class RxDropsPerTick {
 public:
  /// The end of a tick, the socket's running count now: the frames dropped since the last tick.
  std::uint32_t tick(std::uint64_t running_count) noexcept {
    last_ = static_cast<std::uint32_t>(running_count - seen_);  // modulo 2^32, as the kernel counts
    seen_ = running_count;
    if (last_ > 0) ++ticks_;
    return last_;
  }
  /// The frames dropped in the last tick.
  std::uint32_t last() const noexcept { return last_; }
  /// The ticks in which the kernel dropped frames.
  std::uint64_t ticks() const noexcept { return ticks_; }

 private:
  std::uint64_t seen_ = 0;
  std::uint32_t last_ = 0;
  std::uint64_t ticks_ = 0;
};

}  // namespace jointd::can
