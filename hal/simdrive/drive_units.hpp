#pragma once
// Conversions between the plant's SI units and the CiA 402 object units of the simulated drive:
// position actual 0x6064 in encoder increments, velocity actual 0x606C in increments per second,
// target / actual torque 0x6071 / 0x6077 in per mille of the motor rated torque 0x6076 (mN·m).
// Pure, noexcept, real-time safe.

#include <cstdint>

namespace jointd::simdrive {

/// round(θ / 2π · increments_per_revolution), wrapped modulo 2^32 into i32 the way a multi-turn
/// encoder counter overflows (after ±2^31 increments: ±2048 turns at 2^20 increments/turn).
/// Precondition: position_rad finite, increments_per_revolution > 0.
std::int32_t position_increments(double position_rad, std::uint32_t increments_per_revolution) noexcept;

/// round(θ̇ / 2π · increments_per_revolution), saturated to the i32 range (a speed does not wrap).
/// Precondition: velocity_rad_s finite, increments_per_revolution > 0.
std::int32_t velocity_increments_s(double velocity_rad_s, std::uint32_t increments_per_revolution) noexcept;

/// Whether `unit` is a 0x60A9 code the drive can report in: position unit 0xB4 (revolution),
/// time unit 0x47 (minute) or 0x03 (second), power of ten −9..+9, low byte 0.
bool valid_velocity_unit(std::uint32_t unit) noexcept;

/// θ̇ in the 0x60A9 unit `unit` (revolutions of the motor per minute or second × 10^−exponent),
/// rounded and saturated to the i32 range. Precondition: valid_velocity_unit(unit), finite.
std::int32_t velocity_in_unit(double velocity_rad_s, std::uint32_t unit) noexcept;

/// permille / 1000 · rated_torque_mnm / 1000: the torque a target of `permille` ‰ asks for.
double torque_nm(std::int16_t permille, std::uint32_t rated_torque_mnm) noexcept;

}  // namespace jointd::simdrive
