#pragma once
// Bus load of a cyclic frame set, worst case. A classic data frame with an 11-bit identifier and
// n data bytes is 47 + 8·n bits including the 3-bit interframe space, plus at most
// ⌊(33 + 8·n)/4⌋ stuff bits in the 34 + 8·n bits from start of frame to CRC: 55 + 10·n bits in
// all (8 bytes: 135 bits, 135 µs at 1 Mbit/s). Pure and real-time safe; for start-up checks and
// reports.

#include <cstdint>
#include <span>

namespace jointd::can {

/// 55 + 10·data_bytes.
constexpr unsigned frame_bits_worst_case(std::uint8_t data_bytes) noexcept { return 55u + 10u * data_bytes; }

/// Worst-case bits of one cycle that sends one frame of each listed data length.
unsigned cycle_bits_worst_case(std::span<const std::uint8_t> frame_data_bytes) noexcept;

/// Fraction of the bus's capacity (1.0 = 100 %) that the cycle takes when it repeats at
/// cycle_rate_hz on a bus of bitrate_bit_s. Preconditions: cycle_rate_hz ≥ 0, bitrate_bit_s > 0.
double bus_load_fraction(std::span<const std::uint8_t> frame_data_bytes, double cycle_rate_hz,
                         double bitrate_bit_s) noexcept;

}  // namespace jointd::can
