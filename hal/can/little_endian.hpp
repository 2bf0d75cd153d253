#pragma once
// Little-endian fields inside a frame's data bytes: CANopen's byte order for every multi-byte
// field. Shifts, not memcpy, so the code is endian-independent and constexpr.
// Preconditions: offset + the field's size <= kMaxDataBytes. Real-time safe.

#include <cassert>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hal/can/frame.hpp"

namespace jointd::can {

using FrameData = std::array<std::uint8_t, kMaxDataBytes>;

/// The low `size_bytes` bytes of `bits` at `offset`: a field whose width is known only at run time
/// (a PDO mapping entry, an SDO's data). Precondition: offset + size_bytes <= kMaxDataBytes.
constexpr void store_le_bytes(FrameData& data, std::size_t offset, std::size_t size_bytes,
                              std::uint64_t bits) noexcept {
  assert(size_bytes <= sizeof(bits) && offset + size_bytes <= kMaxDataBytes);
  for (std::size_t i = 0; i < size_bytes; ++i) data[offset + i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

/// The `size_bytes` bytes at `offset`, zero-extended. Precondition as store_le_bytes.
constexpr std::uint64_t load_le_bytes(const FrameData& data, std::size_t offset, std::size_t size_bytes) noexcept {
  assert(size_bytes <= sizeof(std::uint64_t) && offset + size_bytes <= kMaxDataBytes);
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < size_bytes; ++i) bits |= std::uint64_t{data[offset + i]} << (8 * i);
  return bits;
}

template <std::integral T>
constexpr void store_le(FrameData& data, std::size_t offset, T value) noexcept {
  store_le_bytes(data, offset, sizeof(T), static_cast<std::make_unsigned_t<T>>(value));
}

template <std::integral T>
constexpr T load_le(const FrameData& data, std::size_t offset) noexcept {
  // two's complement reinterpretation, defined since C++20
  return static_cast<T>(static_cast<std::make_unsigned_t<T>>(load_le_bytes(data, offset, sizeof(T))));
}

}  // namespace jointd::can
