#include "hal/simdrive/drive_units.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace jointd::simdrive {
namespace {

double increments(double angle_rad, std::uint32_t increments_per_revolution) noexcept {
  return std::round(angle_rad / (2.0 * std::numbers::pi) * increments_per_revolution);
}

}  // namespace

std::int32_t position_increments(double position_rad,
                                 std::uint32_t increments_per_revolution) noexcept {
  // fmod keeps the count exact below 2^53 and the conversion to i64 defined for any finite angle;
  // the i64 → u32 → i32 conversions are modulo 2^32 (defined since C++20).
  const double wrapped = std::fmod(increments(position_rad, increments_per_revolution), 0x1p32);
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(static_cast<std::int64_t>(wrapped)));
}

std::int32_t velocity_increments_s(double velocity_rad_s,
                                   std::uint32_t increments_per_revolution) noexcept {
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  const double counts = increments(velocity_rad_s, increments_per_revolution);
  if (counts <= kMin) return std::numeric_limits<std::int32_t>::min();
  if (counts >= kMax) return std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(counts);
}

double torque_nm(std::int16_t permille, std::uint32_t rated_torque_mnm) noexcept {
  return permille * (rated_torque_mnm / 1e6);
}

}  // namespace jointd::simdrive
