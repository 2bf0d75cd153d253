#pragma once
// Process-data mappings (CiA 301, objects 0x1600+k / 0x1A00+k and 0x1400+k / 0x1800+k): which
// objects a PDO carries, in order, packed little-endian from byte 0, on which COB-ID and with
// which transmission type. Both sides use it: the master packs RPDOs and unpacks TPDOs with the
// layouts it wrote to the drive; the simulated drive does the reverse with the layouts it holds.
//
// The cyclic values jointd knows (ProcessData) are the CiA 402 objects below. A TPDO may also map
// objects jointd does not know (their bytes are skipped); an RPDO may map only controlword and
// target torque (anything else would be written as zero on the drive): check_rpdo_layout.
// Entries are whole bytes (8, 16 or 32 bits), at most 64 bits per PDO.
//
// pack_pdo / unpack_pdo run every tick: noexcept, allocation-free (real-time safe). The checks
// return a message for the config error (start-up only).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "hal/can/cob_id.hpp"
#include "hal/can/decode_status.hpp"
#include "hal/can/frame.hpp"
#include "hal/can/little_endian.hpp"

namespace jointd::can {

/// One mapping entry, as sub 1..8 of 0x1600+k / 0x1A00+k hold it: index << 16 | sub << 8 | bits.
struct MappedObject {
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::uint8_t bits = 0;  ///< 8, 16 or 32

  constexpr std::uint32_t entry() const noexcept {
    return static_cast<std::uint32_t>(index) << 16 | static_cast<std::uint32_t>(sub_index) << 8 | bits;
  }
  static constexpr MappedObject from_entry(std::uint32_t entry) noexcept {
    return {static_cast<std::uint16_t>(entry >> 16), static_cast<std::uint8_t>(entry >> 8),
            static_cast<std::uint8_t>(entry)};
  }
  friend bool operator==(const MappedObject&, const MappedObject&) = default;
};

inline constexpr std::size_t kMaxMappedObjects = 8;  ///< CiA 301: sub 1..8 hold 8 bytes' worth

/// The one packing of a mapping, for both sides (the master's ProcessData below, the simulated
/// drive's object dictionary): `entries` little-endian from byte 0 of `data`, each its bits / 8
/// low bytes of raw_of(entry) (a std::uint32_t). Returns the bytes used. An entry that would end
/// past byte 8 is left out with those after it (check_layout refuses such a layout).
template <class RawOf>
constexpr std::uint8_t pack_entries(std::span<const MappedObject> entries, FrameData& data, RawOf&& raw_of) noexcept {
  std::size_t offset = 0;
  for (const MappedObject& o : entries) {
    const std::size_t size = o.bits / 8u;
    if (offset + size > kMaxDataBytes) break;
    store_le_bytes(data, offset, size, raw_of(o));
    offset += size;
  }
  return static_cast<std::uint8_t>(offset);
}

/// The reverse: visit(entry, raw) for each entry in order, raw its bytes of `data` zero-extended
/// (a std::uint32_t), up to the first entry that would end past byte 8.
template <class Visit>
constexpr void unpack_entries(std::span<const MappedObject> entries, const FrameData& data, Visit&& visit) noexcept {
  std::size_t offset = 0;
  for (const MappedObject& o : entries) {
    const std::size_t size = o.bits / 8u;
    if (offset + size > kMaxDataBytes) break;
    visit(o, static_cast<std::uint32_t>(load_le_bytes(data, offset, size)));
    offset += size;
  }
}
/// Transmission types (sub 2 of the communication parameter).
inline constexpr std::uint8_t kTransmissionEverySync = 1;  ///< 1..240: every n-th SYNC
inline constexpr std::uint8_t kTransmissionMaxSyncDivider = 240;
inline constexpr std::uint8_t kTransmissionEventManufacturer = 254;
inline constexpr std::uint8_t kTransmissionEventProfile = 255;
/// Bit 31 of a PDO's COB-ID entry (sub 1): the PDO is not valid (not sent, not received).
inline constexpr std::uint32_t kPdoInvalid = 1u << 31;

/// One PDO: its COB-ID, transmission type and mapped objects.
struct PdoLayout {
  std::uint16_t cob_id = 0;
  std::uint8_t transmission_type = kTransmissionEverySync;
  std::uint8_t count = 0;  ///< entries in use
  std::array<MappedObject, kMaxMappedObjects> objects{};

  std::span<const MappedObject> entries() const noexcept { return {objects.data(), count}; }
  /// The frame's data length: the mapped bits / 8.
  std::uint8_t dlc() const noexcept;
  bool maps(std::uint16_t index) const noexcept;
  /// Appends an entry; false when all 8 are in use.
  bool add(MappedObject object) noexcept;
  friend bool operator==(const PdoLayout&, const PdoLayout&) = default;
};

/// Transmission type 1..240: sent (TPDO) or applied (RPDO) on every n-th SYNC; else event-driven.
constexpr bool is_synchronous(const PdoLayout& layout) noexcept {
  return layout.transmission_type >= kTransmissionEverySync && layout.transmission_type <= kTransmissionMaxSyncDivider;
}

/// The CiA 402 objects jointd exchanges every cycle, in the drive's units.
namespace pdo_object {
inline constexpr MappedObject kControlword{0x6040, 0, 16};             ///< u16
inline constexpr MappedObject kStatusword{0x6041, 0, 16};              ///< u16
inline constexpr MappedObject kModesOfOperationDisplay{0x6061, 0, 8};  ///< i8
inline constexpr MappedObject kPositionActual{0x6064, 0, 32};          ///< i32, increments
inline constexpr MappedObject kVelocityActual{0x606C, 0, 32};          ///< i32, the drive's velocity unit
inline constexpr MappedObject kTargetTorque{0x6071, 0, 16};            ///< i16, ‰ of 0x6076
inline constexpr MappedObject kTorqueActual{0x6077, 0, 16};            ///< i16, ‰ of 0x6076
}  // namespace pdo_object

/// The cyclic values of one drive, as the PDOs carry them.
struct ProcessData {
  std::uint16_t controlword = 0;               ///< 0x6040
  std::int16_t target_torque_permille = 0;     ///< 0x6071
  std::uint16_t statusword = 0;                ///< 0x6041
  std::int32_t position_actual_inc = 0;        ///< 0x6064
  std::int32_t velocity_actual = 0;            ///< 0x606C, the drive's velocity unit (0x60A9)
  std::int16_t torque_actual_permille = 0;     ///< 0x6077
  std::int8_t modes_of_operation_display = 0;  ///< 0x6061
  friend bool operator==(const ProcessData&, const ProcessData&) = default;
};

/// Which ProcessData fields a PDO carries: a bit per field.
enum class ProcessField : std::uint8_t {
  controlword = 1u << 0,
  target_torque = 1u << 1,
  statusword = 1u << 2,
  position_actual = 1u << 3,
  velocity_actual = 1u << 4,
  torque_actual = 1u << 5,
  modes_of_operation_display = 1u << 6,
};
using ProcessFields = std::uint8_t;
constexpr ProcessFields operator|(ProcessField a, ProcessField b) noexcept {
  return static_cast<ProcessFields>(static_cast<std::uint8_t>(a) | static_cast<std::uint8_t>(b));
}
constexpr ProcessFields operator|(ProcessFields a, ProcessField b) noexcept {
  return static_cast<ProcessFields>(a | static_cast<std::uint8_t>(b));
}
constexpr bool has(ProcessFields set, ProcessField f) noexcept { return (set & static_cast<std::uint8_t>(f)) != 0; }

/// The fields a layout carries (objects jointd does not know add none).
ProcessFields fields_of(const PdoLayout& layout) noexcept;

/// The frame of `layout` with the mapped fields of `data`; objects jointd does not know are zero.
Frame pack_pdo(const PdoLayout& layout, const ProcessData& data) noexcept;
/// Reads the mapped fields of `frame` into `data` (the others are left as they are) and returns
/// which were read; wrong_cob_id / wrong_dlc when the frame is not this PDO.
Decoded<ProcessFields> unpack_pdo(const PdoLayout& layout, const Frame& frame, ProcessData& data) noexcept;

/// Why a layout cannot be used, for a config error ("entry 0x60FF:00 of 24 bits: ..."); nullopt
/// when it can: entries of 8, 16 or 32 bits, at most 64 bits in all, a known object with the
/// width of its type, each at most once, a COB-ID of 0x181..0x57F.
std::optional<std::string> check_layout(const PdoLayout& layout);
/// check_layout and, for an RPDO, only controlword and target torque.
std::optional<std::string> check_rpdo_layout(const PdoLayout& layout);

/// docs/design.md's default mapping, transmission type 1 (every SYNC):
///   RPDO1 0x200 + n  controlword, target torque
///   TPDO1 0x180 + n  statusword, position actual, torque actual
///   TPDO2 0x280 + n  velocity actual, modes of operation display
PdoLayout default_rpdo1(NodeId node) noexcept;
PdoLayout default_tpdo1(NodeId node) noexcept;
PdoLayout default_tpdo2(NodeId node) noexcept;

inline constexpr std::size_t kMaxPdos = 4;  ///< RPDO1..4 and TPDO1..4 of the predefined set

/// A drive's whole cyclic mapping: the RPDOs the master sends and the TPDOs the drive sends, each
/// at most kMaxPdos, in PDO-number order (rpdos[k] is RPDO k+1: 0x1400+k / 0x1600+k).
struct PdoMapping {
  std::array<PdoLayout, kMaxPdos> rpdos{};
  std::array<PdoLayout, kMaxPdos> tpdos{};
  std::uint8_t rpdo_count = 0;
  std::uint8_t tpdo_count = 0;

  std::span<const PdoLayout> rx() const noexcept { return {rpdos.data(), rpdo_count}; }
  std::span<const PdoLayout> tx() const noexcept { return {tpdos.data(), tpdo_count}; }
  /// The fields all TPDOs carry together.
  ProcessFields tx_fields() const noexcept;
  friend bool operator==(const PdoMapping&, const PdoMapping&) = default;
};

/// RPDO1, TPDO1 and TPDO2 as above.
PdoMapping default_mapping(NodeId node) noexcept;

/// The compact mapping (docs/drives.md, "The compact mapping"): 210 synchronous bits per drive and
/// cycle instead of the default's 335, so three drives fit a 1 Mbit/s bus at 1 kHz under 70 %:
///   RPDO1 0x200 + n  type 1    target torque
///   RPDO2 0x300 + n  type 255  controlword, sent by the master when it changes
///   TPDO1 0x180 + n  type 1    position actual, velocity actual
///   TPDO2 0x280 + n  type 255  statusword, sent by the drive when it changes
/// Torque actual and the mode display are not mapped.
PdoMapping compact_mapping(NodeId node) noexcept;

/// Why a mapping cannot drive a joint, for a config error; nullopt when it can: every layout
/// passes its check, the RPDOs carry controlword and target torque, the TPDOs statusword and
/// position actual, no field twice, distinct COB-IDs.
std::optional<std::string> check_mapping(const PdoMapping& mapping);

}  // namespace jointd::can
