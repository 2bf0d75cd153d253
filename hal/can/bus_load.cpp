#include "hal/can/bus_load.hpp"

namespace jointd::can {

unsigned cycle_bits_worst_case(std::span<const std::uint8_t> frame_data_bytes) noexcept {
  unsigned bits = 0;
  for (const std::uint8_t n : frame_data_bytes) bits += frame_bits_worst_case(n);
  return bits;
}

double bus_load_fraction(std::span<const std::uint8_t> frame_data_bytes, double cycle_rate_hz,
                         double bitrate_bit_s) noexcept {
  return cycle_bits_worst_case(frame_data_bytes) * cycle_rate_hz / bitrate_bit_s;
}

}  // namespace jointd::can
