#pragma once
// SI units at the joint ↔ a CiA 402 drive's units at the motor: position in encoder increments
// (0x6064, i32), velocity in the drive's velocity unit (0x606C, i32: increments per second or
// what 0x60A9 says, velocity_unit_rad_s), torque in per mille of the motor's rated torque (0x6071 /
// 0x6077, i16; 0x6076 in mN·m). Between motor and joint: the gear (joint torque = motor torque ×
// gear_ratio, joint angle = motor angle / gear_ratio), the direction (±1: −1 when the drive's
// positive sense is the joint's negative) and the position offset (the encoder reading at θ = 0).
//
// The member functions are pure, noexcept and allocation-free: the cyclic path calls them every
// tick. velocity_unit_rad_s() (start-up) turns a 0x60A9 code into the factor.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>

namespace jointd::can {

/// The 0x60A9 code jointd uses for "increments per second" (not a CiA 402 code: its position-unit
/// byte 0xFF is no unit). The default of 0x606C on drives without 0x60A9.
inline constexpr std::uint32_t kVelocityIncrementsPerSecond = 0xFFFFFFFFu;

/// 0x60A9's bytes: power of ten (signed, bits 31–24), position unit (23–16), time unit (15–8).
inline constexpr std::uint8_t kUnitRevolution = 0xB4;
inline constexpr std::uint8_t kUnitSecond = 0x03;
inline constexpr std::uint8_t kUnitMinute = 0x47;
/// 0x00B44700: 1 rpm, the common factory setting.
inline constexpr std::uint32_t kVelocityRpm = 0x00B44700u;

/// Motor rad/s per unit of 0x606C for a 0x60A9 code: revolutions (0xB4) per second (0x03) or per
/// minute (0x47), times 10^k for k in −9..+9; or increments per second
/// (kVelocityIncrementsPerSecond). nullopt for any other code (the caller names it in its error).
std::optional<double> velocity_unit_rad_s(std::uint32_t code, double increments_per_revolution) noexcept;

struct DriveUnits {
  double increments_per_revolution = 1048576.0;  ///< of the motor's encoder, > 0
  double rated_torque_nm = 1.0;                  ///< 0x6076 / 1000, > 0
  double gear_ratio = 1.0;                       ///< motor revolutions per joint revolution, > 0
  int direction = 1;                             ///< +1 or −1
  std::int32_t position_offset_inc = 0;          ///< the encoder reading at θ = 0
  /// Motor rad/s per unit of 0x606C (velocity_unit_rad_s); 0: derived as increments per second.
  double velocity_unit_rad_s = 0.0;

  /// Joint angle of an encoder reading. The difference to the offset is taken modulo 2^32, the
  /// way the i32 counter wraps, so the angle is right across a wrap of the counter as long as the
  /// joint stays within ±2^31 increments of θ = 0 (±2048 motor turns at 2^20 increments/turn).
  double position_rad(std::int32_t increments) const noexcept {
    const auto from_zero = static_cast<std::int32_t>(static_cast<std::uint32_t>(increments) -
                                                     static_cast<std::uint32_t>(position_offset_inc));
    return static_cast<double>(from_zero) *
           (direction * 2.0 * std::numbers::pi / (increments_per_revolution * gear_ratio));
  }
  /// Joint velocity of a 0x606C value.
  double velocity_rad_s(std::int32_t raw) const noexcept {
    return static_cast<double>(raw) * (direction * motor_rad_s_per_unit() / gear_ratio);
  }
  /// Joint torque of a 0x6077 value.
  double torque_nm(std::int16_t permille) const noexcept {
    return static_cast<double>(permille) * (direction * rated_torque_nm * gear_ratio / 1000.0);
  }
  /// The 0x6071 value for a joint torque, saturated to ±limit_nm (at the joint) and to the i16
  /// range, rounded to the nearest per mille. A non-finite torque commands zero (the finite-value
  /// guard of last resort).
  std::int16_t torque_permille(double joint_torque_nm, double limit_nm) const noexcept {
    if (!std::isfinite(joint_torque_nm)) return 0;
    const double t = std::clamp(joint_torque_nm, -limit_nm, limit_nm);
    const double permille = std::round(t * (direction * 1000.0 / (rated_torque_nm * gear_ratio)));
    return saturate<std::int16_t>(permille);
  }

  // --- the inverse conversions: what a drive sends for a joint state (simulator, tests) -------

  /// The encoder reading at a joint angle, wrapped modulo 2^32 like the drive's counter.
  /// Precondition: position_rad finite.
  std::int32_t position_increments(double position_rad) const noexcept {
    const double counts =
        std::round(position_rad * (direction * increments_per_revolution * gear_ratio / (2.0 * std::numbers::pi)));
    // fmod keeps the conversion to i64 defined for any finite angle; i64 → u32 is modulo 2^32.
    const auto from_zero = static_cast<std::uint32_t>(static_cast<std::int64_t>(std::fmod(counts, 0x1p32)));
    return static_cast<std::int32_t>(from_zero + static_cast<std::uint32_t>(position_offset_inc));
  }
  /// The 0x606C value at a joint velocity, rounded, saturated to i32 (a speed does not wrap).
  std::int32_t velocity_raw(double velocity_rad_s_value) const noexcept {
    if (!std::isfinite(velocity_rad_s_value)) return 0;
    return saturate<std::int32_t>(std::round(velocity_rad_s_value * (direction * gear_ratio / motor_rad_s_per_unit())));
  }

  /// Motor rad/s per unit of 0x606C.
  double motor_rad_s_per_unit() const noexcept {
    return velocity_unit_rad_s > 0.0 ? velocity_unit_rad_s : 2.0 * std::numbers::pi / increments_per_revolution;
  }

 private:
  template <typename T>
  static T saturate(double v) noexcept {
    constexpr double lo = std::numeric_limits<T>::min(), hi = std::numeric_limits<T>::max();
    return static_cast<T>(std::clamp(v, lo, hi));
  }
};

inline std::optional<double> velocity_unit_rad_s(std::uint32_t code, double increments_per_revolution) noexcept {
  if (code == kVelocityIncrementsPerSecond) return 2.0 * std::numbers::pi / increments_per_revolution;
  const auto exponent = static_cast<std::int8_t>(static_cast<std::uint8_t>(code >> 24));
  const auto position_unit = static_cast<std::uint8_t>(code >> 16);
  const auto time_unit = static_cast<std::uint8_t>(code >> 8);
  const auto reserved = static_cast<std::uint8_t>(code);
  if (position_unit != kUnitRevolution || reserved != 0 || exponent < -9 || exponent > 9) return std::nullopt;
  double per_second = 0.0;
  if (time_unit == kUnitSecond)
    per_second = 1.0;
  else if (time_unit == kUnitMinute)
    per_second = 1.0 / 60.0;
  else
    return std::nullopt;
  return 2.0 * std::numbers::pi * per_second * std::pow(10.0, exponent);
}

}  // namespace jointd::can
