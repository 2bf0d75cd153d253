#pragma once
// The frames one call into the simulated drive produces: a fixed-capacity buffer, so that handling
// a frame never allocates. Real-time safe.

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <span>

#include "hal/can/frame.hpp"

namespace jointd::simdrive {

class FrameBuffer {
 public:
  /// The most one call can produce: at a SYNC, 4 synchronous and 4 event-driven TPDOs + an
  /// injected stray SDO response + EMCYs (a cleared communication error, an injected fault, a
  /// heartbeat timeout, boot warnings after a boot-up), with room to spare.
  static constexpr std::size_t kCapacity = 24;

  void clear() noexcept { size_ = 0; }
  /// Keeps the first `size` frames (no more than there are).
  void truncate(std::size_t size) noexcept { size_ = std::min(size, size_); }
  /// Precondition: fewer than kCapacity frames (the drive never produces more per call).
  void push(const can::Frame& frame) noexcept {
    assert(size_ < kCapacity);
    if (size_ == kCapacity) return;  // a broken precondition loses a frame, never memory
    frames_[size_++] = frame;
  }
  std::span<const can::Frame> frames() const noexcept { return {frames_.data(), size_}; }

 private:
  std::array<can::Frame, kCapacity> frames_{};
  std::size_t size_ = 0;
};

}  // namespace jointd::simdrive
