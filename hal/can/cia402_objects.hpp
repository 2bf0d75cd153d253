#pragma once
// The CiA 402 objects jointd uses, with their types and units, and the one mode it runs in.
// Torques are in per mille of the motor rated torque (0x6076, mN·m); position is in encoder
// increments and velocity in increments per second (increments per revolution: configuration).

#include <cstdint>

#include "hal/can/sdo.hpp"

namespace jointd::can::cia402 {

inline constexpr ObjectAddress kControlword{0x6040, 0};              ///< u16
inline constexpr ObjectAddress kStatusword{0x6041, 0};               ///< u16
inline constexpr ObjectAddress kModesOfOperation{0x6060, 0};         ///< i8
inline constexpr ObjectAddress kModesOfOperationDisplay{0x6061, 0};  ///< i8
inline constexpr ObjectAddress kPositionActual{0x6064, 0};           ///< i32, increments
inline constexpr ObjectAddress kVelocityActual{0x606C, 0};           ///< i32, increments/s
inline constexpr ObjectAddress kTargetTorque{0x6071, 0};             ///< i16, ‰ of rated torque
inline constexpr ObjectAddress kMotorRatedTorque{0x6076, 0};         ///< u32, mN·m
inline constexpr ObjectAddress kTorqueActual{0x6077, 0};             ///< i16, ‰ of rated torque

/// Value of 0x6060 / 0x6061 for cyclic synchronous torque mode.
inline constexpr std::int8_t kModeCyclicSynchronousTorque = 10;

}  // namespace jointd::can::cia402
