#pragma once
// Little-endian fields inside a frame's data bytes: CANopen's byte order for every multi-byte
// field. Shifts, not memcpy, so the code is endian-independent and constexpr.
// Precondition of both: offset + sizeof(T) <= kMaxDataBytes. Real-time safe.

#include <cassert>
#include <concepts>
#include <cstddef>
#include <type_traits>

#include "hal/can/frame.hpp"

namespace jointd::can {

using FrameData = std::array<std::uint8_t, kMaxDataBytes>;

template <std::integral T>
constexpr void store_le(FrameData& data, std::size_t offset, T value) noexcept {
  assert(offset + sizeof(T) <= kMaxDataBytes);
  const auto bits = static_cast<std::make_unsigned_t<T>>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    data[offset + i] = static_cast<std::uint8_t>(bits >> (8 * i));
  }
}

template <std::integral T>
constexpr T load_le(const FrameData& data, std::size_t offset) noexcept {
  assert(offset + sizeof(T) <= kMaxDataBytes);
  using Bits = std::make_unsigned_t<T>;
  Bits bits = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    const auto byte = static_cast<Bits>(data[offset + i]);
    bits = static_cast<Bits>(bits | static_cast<Bits>(byte << (8 * i)));
  }
  return static_cast<T>(bits);  // two's complement reinterpretation, defined since C++20
}

}  // namespace jointd::can
