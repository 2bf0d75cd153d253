#pragma once
// A classic CAN data frame with an 11-bit identifier, as CANopen uses it. A plain value type:
// the codec builds and reads these, only the socket layer converts them to `struct can_frame`.
// Real-time safe (trivially copyable, no allocation), except to_candump, which allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace jointd::can {

inline constexpr std::size_t kMaxDataBytes = 8;
inline constexpr std::uint16_t kMaxCobId = 0x7FF;  ///< 11-bit identifier space

struct Frame {
  std::uint16_t cob_id = 0;  ///< 0..kMaxCobId
  std::uint8_t dlc = 0;      ///< data bytes in use, 0..kMaxDataBytes
  /// Bytes at and past dlc are zero in every frame the codec or the socket layer produces, so
  /// that two frames with the same content compare equal.
  std::array<std::uint8_t, kMaxDataBytes> data{};

  friend bool operator==(const Frame&, const Frame&) = default;
};

/// The frame as candump's compact form prints it ("601#2F6060000A000000"): for logs and test
/// failure messages. Allocates; not for the real-time path.
std::string to_candump(const Frame& frame);

}  // namespace jointd::can
