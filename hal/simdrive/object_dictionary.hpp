#pragma once
// The simulated drive's object dictionary: which objects exist, their size and access, and the
// checks an expedited SDO server makes before touching a value. The values themselves live in
// SimDrive, which also rejects values out of an object's range (SdoAbortCode::invalid_value).
// Pure, noexcept, real-time safe.
//
//   0x1000      device type                 u32 ro  0x00020192 (CiA 402, servo drive)
//   0x1001      error register              u8  ro
//   0x1017      producer heartbeat time     u16 rw  ms, 0 = off
//   0x1018      identity                    sub 0 u8 ro = 4; subs 1 vendor-ID, 2 product code,
//                                           3 revision, 4 serial number: u32 ro
//   0x6040      controlword                 u16 rw
//   0x6041      statusword                  u16 ro
//   0x605A      quick stop option code      i16 rw  only 2 accepted
//   0x605E      fault reaction option code  i16 rw  only 0 accepted (torque off, motor coasts)
//   0x6060      modes of operation          i8  rw  only 10 (CST) accepted
//   0x6061      modes of operation display  i8  ro
//   0x6064      position actual value       i32 ro  increments
//   0x606C      velocity actual value       i32 ro  increments/s
//   0x6071      target torque               i16 rw  ‰ of 0x6076
//   0x6076      motor rated torque          u32 ro  mN·m (configuration)
//   0x6077      torque actual value         i16 ro  ‰ of 0x6076
//   0x6502      supported drive modes       u32 ro  bit 9: CST only

#include <cstdint>
#include <optional>

#include "hal/can/sdo.hpp"
#include "hal/can/sdo_abort.hpp"

namespace jointd::simdrive {

namespace object {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kHeartbeatTime = 0x1017;
inline constexpr std::uint16_t kIdentity = 0x1018;
inline constexpr std::uint16_t kQuickStopOptionCode = 0x605A;
inline constexpr std::uint16_t kFaultReactionOptionCode = 0x605E;
inline constexpr std::uint16_t kSupportedDriveModes = 0x6502;
}  // namespace object

/// Identity object 0x1018 contents. Vendor-ID 0: no CiA-assigned vendor, this is a simulation.
namespace identity {
inline constexpr std::uint8_t kEntries = 4;
inline constexpr std::uint32_t kVendorId = 0;
inline constexpr std::uint32_t kProductCode = 0x00000402;
inline constexpr std::uint32_t kRevision = 0x00010000;  ///< 1.0
}  // namespace identity

inline constexpr std::uint32_t kDeviceTypeServoDrive = 0x00020192;
inline constexpr std::int16_t kQuickStopOptionRampToSwitchOnDisabled = 2;
inline constexpr std::int16_t kFaultReactionOptionCoast = 0;
inline constexpr std::uint32_t kSupportedDriveModesCst = 1u << 9;

/// Why a read of `object` cannot be answered (object_does_not_exist, sub_index_does_not_exist),
/// or std::nullopt when it can.
std::optional<can::SdoAbortCode> check_read(can::ObjectAddress object) noexcept;

/// Why a write of `data` to `object` cannot be done: the object or sub-index does not exist,
/// it is read-only (write_of_read_only), or the transfer's size differs from the object's
/// (length_too_high / length_too_low); std::nullopt when the write may proceed.
std::optional<can::SdoAbortCode> check_write(can::ObjectAddress object, can::SdoData data) noexcept;

}  // namespace jointd::simdrive
