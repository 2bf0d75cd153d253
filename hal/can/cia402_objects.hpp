#pragma once
// The CiA 301 and CiA 402 objects jointd uses, with their types and units, and the one mode it
// runs in. Torques are in per mille of the motor rated torque (0x6076, mN·m); position is in
// encoder increments and velocity in the drive's velocity unit (0x60A9; increments per second
// where the drive has none). docs/drives.md says what the master writes to each, and when.

#include <cstdint>

#include "hal/can/sdo.hpp"

namespace jointd::can::cia301 {

inline constexpr ObjectAddress kDeviceType{0x1000, 0};                ///< u32, low 16 bits: profile
inline constexpr ObjectAddress kCommunicationCyclePeriod{0x1006, 0};  ///< u32, µs
inline constexpr ObjectAddress kDeviceName{0x1008, 0};                ///< visible string
inline constexpr ObjectAddress kEmcyInhibitTime{0x1015, 0};           ///< u16, 100 µs
inline constexpr ObjectAddress kConsumerHeartbeat1{0x1016, 1};        ///< u32, node << 16 | ms
inline constexpr ObjectAddress kProducerHeartbeatTime{0x1017, 0};     ///< u16, ms
inline constexpr ObjectAddress kVendorId{0x1018, 1};                  ///< u32
inline constexpr ObjectAddress kProductCode{0x1018, 2};               ///< u32
inline constexpr ObjectAddress kSyncCounterOverflow{0x1019, 0};       ///< u8, 0 or 2..240

/// PDO parameter records: 0x1400 + k / 0x1600 + k is RPDO k+1, 0x1800 + k / 0x1A00 + k TPDO k+1.
inline constexpr std::uint16_t kRpdoCommunication = 0x1400;
inline constexpr std::uint16_t kRpdoMapping = 0x1600;
inline constexpr std::uint16_t kTpdoCommunication = 0x1800;
inline constexpr std::uint16_t kTpdoMapping = 0x1A00;
inline constexpr std::uint8_t kPdoCobId = 1;             ///< communication sub 1, u32
inline constexpr std::uint8_t kPdoTransmissionType = 2;  ///< communication sub 2, u8
inline constexpr std::uint8_t kPdoMappingCount = 0;      ///< mapping sub 0, u8; entries 1..8 u32
/// Bit 30 of a PDO's COB-ID entry: no RTR allowed. Kept as the drive has it.
inline constexpr std::uint32_t kPdoNoRtr = 1u << 30;

/// The profile in 0x1000's low 16 bits of a drive.
inline constexpr std::uint16_t kProfileDrive = 402;

}  // namespace jointd::can::cia301

namespace jointd::can::cia402 {

inline constexpr ObjectAddress kAbortConnectionOptionCode{0x6007, 0};  ///< i16

inline constexpr ObjectAddress kControlword{0x6040, 0};                  ///< u16
inline constexpr ObjectAddress kStatusword{0x6041, 0};                   ///< u16
inline constexpr ObjectAddress kQuickStopOptionCode{0x605A, 0};          ///< i16
inline constexpr ObjectAddress kModesOfOperation{0x6060, 0};             ///< i8
inline constexpr ObjectAddress kModesOfOperationDisplay{0x6061, 0};      ///< i8
inline constexpr ObjectAddress kPositionActual{0x6064, 0};               ///< i32, increments
inline constexpr ObjectAddress kVelocityActual{0x606C, 0};               ///< i32, 0x60A9's unit
inline constexpr ObjectAddress kTargetTorque{0x6071, 0};                 ///< i16, ‰ of rated torque
inline constexpr ObjectAddress kMotorRatedTorque{0x6076, 0};             ///< u32, mN·m
inline constexpr ObjectAddress kMaxTorque{0x6072, 0};                    ///< u16, ‰ of rated torque
inline constexpr ObjectAddress kTorqueActual{0x6077, 0};                 ///< i16, ‰ of rated torque
inline constexpr ObjectAddress kSiUnitVelocity{0x60A9, 0};               ///< u32, drive_units.hpp
inline constexpr ObjectAddress kInterpolationPeriodValue{0x60C2, 1};     ///< u8
inline constexpr ObjectAddress kInterpolationPeriodExponent{0x60C2, 2};  ///< i8, power of ten (s)
inline constexpr ObjectAddress kSupportedDriveModes{0x6502, 0};          ///< u32

/// 0x6502's bit for cyclic synchronous torque mode.
inline constexpr std::uint32_t kSupportsCyclicSynchronousTorque = 1u << 9;

/// Value of 0x6060 / 0x6061 for cyclic synchronous torque mode.
inline constexpr std::int8_t kModeCyclicSynchronousTorque = 10;

}  // namespace jointd::can::cia402
