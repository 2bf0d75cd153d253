#pragma once
// The simulated drive's object dictionary: which objects exist, their size, access and PDO
// mappability, and the checks an SDO server makes before touching a value. The values live in
// SimDrive (and PdoParameters), which also rejects values out of an object's range
// (SdoAbortCode::invalid_value) and writes the device state forbids (0x08000022).
// Pure, noexcept, real-time safe.
//
//   0x1000      device type                 u32 ro  configured (default 0x00020192, CiA 402)
//   0x1001      error register              u8  ro  T
//   0x1003      pre-defined error field     sub 0 u8 rw (count; write 0 to clear),
//                                           subs 1..8 u32 ro (code | info << 16, newest first)
//   0x1006      communication cycle period  u32 rw  µs, 0 = not used
//   0x1008      manufacturer device name    string ro (segmented upload)
//   0x1016      consumer heartbeat time     sub 0 u8 ro = 4; subs 1..4 u32 rw
//                                           (node-ID << 16 | ms)
//   0x1017      producer heartbeat time     u16 rw  ms, 0 = off
//   0x1018      identity                    sub 0 u8 ro = 4; subs 1 vendor-ID, 2 product code,
//                                           3 revision, 4 serial number: u32 ro
//   0x1019      SYNC counter overflow       u8  rw  0 or 2..240
//   0x1400+k    RPDO k+1 communication      sub 0 u8 ro = 5; 1 COB-ID u32, 2 type u8,
//   0x1800+k    TPDO k+1 communication      3 inhibit u16 (100 µs), 5 event timer u16 (ms): rw
//   0x1600+k    RPDO k+1 mapping            sub 0 u8 rw (count), subs 1..8 u32 rw
//   0x1A00+k    TPDO k+1 mapping            (k = 0..3; the procedure: pdo_parameters.hpp)
//   0x6007      abort connection option     i16 rw  0..3
//   0x6040      controlword                 u16 rw  R
//   0x6041      statusword                  u16 ro  T
//   0x605A      quick stop option code      i16 rw  0, 1, 2, 5, 6
//   0x605E      fault reaction option code  i16 rw  only 0 accepted (torque off, motor coasts)
//   0x6060      modes of operation          i8  rw  R; only 10 (CST) accepted
//   0x6061      modes of operation display  i8  ro  T
//   0x6064      position actual value       i32 ro  T  increments
//   0x606C      velocity actual value       i32 ro  T  increments/s, or the unit of 0x60A9
//   0x6071      target torque               i16 rw  R T  ‰ of 0x6076
//   0x6072      max torque                  u16 rw  R  ‰ of 0x6076
//   0x6076      motor rated torque          u32 ro (rw when the master must write it)  mN·m
//   0x6077      torque actual value         i16 ro  T  ‰ of 0x6076
//   0x60A9      SI unit velocity            u32 rw  only when configured (profile)
//   0x60C2      interpolation time period   sub 0 u8 ro = 2; sub 1 u8 rw value, sub 2 i8 rw
//                                           power of ten (s)
//   0x6502      supported drive modes       u32 ro  configured (default bit 9: CST)
//
// R: RPDO-mappable, T: TPDO-mappable (besides the dummy entries 0x0002..0x0007 in RPDOs).

#include <cstdint>
#include <optional>

#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo.hpp"
#include "hal/can/sdo_abort.hpp"

namespace jointd::simdrive {

namespace object {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kErrorHistory = 0x1003;
inline constexpr std::uint16_t kCommunicationCyclePeriod = 0x1006;
inline constexpr std::uint16_t kDeviceName = 0x1008;
inline constexpr std::uint16_t kConsumerHeartbeat = 0x1016;
inline constexpr std::uint16_t kHeartbeatTime = 0x1017;
inline constexpr std::uint16_t kIdentity = 0x1018;
inline constexpr std::uint16_t kSyncCounterOverflow = 0x1019;
inline constexpr std::uint16_t kRpdoCommunication = 0x1400;
inline constexpr std::uint16_t kRpdoMapping = 0x1600;
inline constexpr std::uint16_t kTpdoCommunication = 0x1800;
inline constexpr std::uint16_t kTpdoMapping = 0x1A00;
inline constexpr std::uint16_t kAbortConnectionOptionCode = 0x6007;
inline constexpr std::uint16_t kQuickStopOptionCode = 0x605A;
inline constexpr std::uint16_t kFaultReactionOptionCode = 0x605E;
inline constexpr std::uint16_t kMaxTorque = 0x6072;
inline constexpr std::uint16_t kSiUnitVelocity = 0x60A9;
inline constexpr std::uint16_t kInterpolationTimePeriod = 0x60C2;
inline constexpr std::uint16_t kSupportedDriveModes = 0x6502;
}  // namespace object

inline constexpr std::uint8_t kIdentityEntries = 4;
inline constexpr std::uint8_t kErrorHistoryLength = 8;
inline constexpr std::int16_t kFaultReactionOptionCoast = 0;

/// The communication parameter's sub 0 (highest sub-index: 5, the event timer).
inline constexpr std::uint8_t kPdoCommunicationEntries = 5;

enum class Access : std::uint8_t { read_only, read_write };
enum class PdoDirection : std::uint8_t { receive, transmit };

struct ObjectInfo {
  /// The object's size in bytes; 0 for a string (0x1008: its length is the value's).
  std::uint8_t size_bytes = 0;
  Access access = Access::read_only;
  bool rx_mappable = false;
  bool tx_mappable = false;
};

/// The object at `object`, or the abort that says which part of the address is unknown
/// (object_does_not_exist, sub_index_does_not_exist). `has_velocity_unit`: 0x60A9 exists.
struct Lookup {
  std::optional<ObjectInfo> info;
  can::SdoAbortCode missing = can::SdoAbortCode::object_does_not_exist;
};
Lookup find_object(can::ObjectAddress object, bool has_velocity_unit) noexcept;

/// Why a write of `data` to `object` (described by `info`) cannot be done: read-only
/// (write_of_read_only) or the transfer's size differs from the object's (length_too_high /
/// length_too_low); std::nullopt when the write may proceed.
std::optional<can::SdoAbortCode> check_write(const ObjectInfo& info, can::SdoData data) noexcept;

/// Why `entry` cannot be mapped into a PDO of `direction` (object_not_mappable: an unknown,
/// unmappable or string object, or `bits` not the object's width; RPDOs also take the dummy
/// entries 0x0002..0x0007 of their type's width); std::nullopt when it can.
std::optional<can::SdoAbortCode> check_mappable(can::MappedObject entry, PdoDirection direction,
                                                bool has_velocity_unit) noexcept;

}  // namespace jointd::simdrive
