#pragma once
// SI units ↔ a CiA 402 drive's units: position in encoder increments (increments per revolution
// from the config), velocity in increments per second, torque in per mille of the motor's rated
// torque (0x6076, mN·m). Pure, noexcept, real-time safe.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace jointd::can {

struct DriveUnits {
  double increments_per_revolution = 1048576.0;
  double rated_torque_nm = 1.0;  ///< 0x6076 / 1000

  double position_rad(std::int32_t increments) const noexcept {
    return static_cast<double>(increments) * (2.0 * std::numbers::pi / increments_per_revolution);
  }
  double velocity_rad_s(std::int32_t increments_s) const noexcept {
    return static_cast<double>(increments_s) * (2.0 * std::numbers::pi / increments_per_revolution);
  }
  double torque_nm(std::int16_t permille) const noexcept {
    return static_cast<double>(permille) * rated_torque_nm / 1000.0;
  }
  /// The torque to command, saturated to ±limit_nm and to the i16 range, rounded to the nearest
  /// per mille. A non-finite torque commands zero (the finite-value guard of last resort).
  std::int16_t torque_permille(double torque_nm_value, double limit_nm) const noexcept {
    if (!std::isfinite(torque_nm_value)) return 0;
    const double t = std::clamp(torque_nm_value, -limit_nm, limit_nm);
    const double permille = std::round(t * 1000.0 / rated_torque_nm);
    constexpr double lo = std::numeric_limits<std::int16_t>::min(), hi = std::numeric_limits<std::int16_t>::max();
    return static_cast<std::int16_t>(std::clamp(permille, lo, hi));
  }
};

}  // namespace jointd::can
