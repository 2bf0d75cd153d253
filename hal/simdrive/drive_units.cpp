#include "hal/simdrive/drive_units.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace jointd::simdrive {
namespace {

double increments(double angle_rad, std::uint32_t increments_per_revolution) noexcept {
  return std::round(angle_rad / (2.0 * std::numbers::pi) * increments_per_revolution);
}

/// round(value), saturated to the i32 range (a speed does not wrap).
std::int32_t saturate_i32(double value) noexcept {
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  const double rounded = std::round(value);
  if (rounded <= kMin) return std::numeric_limits<std::int32_t>::min();
  if (rounded >= kMax) return std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(rounded);
}

}  // namespace

std::int32_t position_increments(double position_rad, std::uint32_t increments_per_revolution) noexcept {
  // fmod keeps the count exact below 2^53 and the conversion to i64 defined for any finite angle;
  // the i64 → u32 → i32 conversions are modulo 2^32 (defined since C++20).
  const double wrapped = std::fmod(increments(position_rad, increments_per_revolution), 0x1p32);
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::int64_t>(wrapped)));
}

std::int32_t velocity_increments_s(double velocity_rad_s, std::uint32_t increments_per_revolution) noexcept {
  return saturate_i32(increments(velocity_rad_s, increments_per_revolution));
}

bool valid_velocity_unit(std::uint32_t unit) noexcept {
  const auto exponent = static_cast<std::int8_t>(unit >> 24);
  const auto position = static_cast<std::uint8_t>(unit >> 16);
  const auto time = static_cast<std::uint8_t>(unit >> 8);
  return (unit & 0xFF) == 0 && position == 0xB4 && (time == 0x47 || time == 0x03) && exponent >= -9 && exponent <= 9;
}

std::int32_t velocity_in_unit(double velocity_rad_s, std::uint32_t unit) noexcept {
  const auto exponent = static_cast<std::int8_t>(unit >> 24);
  const double per_time_unit = static_cast<std::uint8_t>(unit >> 8) == 0x47 ? 60.0 : 1.0;
  const double value = velocity_rad_s / (2.0 * std::numbers::pi) * per_time_unit * std::pow(10.0, -exponent);
  return saturate_i32(value);
}

double torque_nm(std::int16_t permille, std::uint32_t rated_torque_mnm) noexcept {
  return permille * (rated_torque_mnm / 1e6);
}

}  // namespace jointd::simdrive
