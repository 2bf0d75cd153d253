#pragma once
// The PDO communication and mapping parameters of one drive (CiA 301 0x1400+k / 0x1600+k for
// RPDO k+1, 0x1800+k / 0x1A00+k for TPDO k+1, k = 0..3): their values, the stored values reset
// communication restores, and CiA 301's procedure for changing them, with the abort codes
// CANopenNode (CO_PDO.c) answers:
//
//   mapping sub 1..8 while the PDO is valid or mapping sub 0 ≠ 0   0x06010000 unsupported access
//   mapping sub 0 while the PDO is valid                           0x06010000
//   mapping sub 0 > 8, or the entries 1..sub 0 exceed 64 bits      0x06040042 PDO length exceeded
//   an entry that is not mappable (object_dictionary.hpp)          0x06040041 cannot be mapped
//   sub 0 over an entry that is not mappable                       0x06040041
//   COB-ID: bits 11..29 set, a valid PDO's CAN-ID changed, valid with an empty mapping, or a
//           restricted CAN-ID (0, 0x001..0x07F, 0x101..0x180, 0x581..0x5FF, 0x601..0x67F,
//           0x6E0..0x6FF, 0x701..0x77F, 0x780..0x7FF)                0x06090030 invalid value
//   transmission type 241..253 (no RTR-only PDOs)                  0x06090030
//   inhibit time while the PDO is valid                            0x06090030
//
// Whether a write is allowed in the NMT state (pre-operational only) is SimDrive's check.
// Everything is noexcept and real-time safe.

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "hal/can/cob_id.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo.hpp"
#include "hal/can/sdo_abort.hpp"
#include "hal/simdrive/drive_profile.hpp"
#include "hal/simdrive/object_dictionary.hpp"

namespace jointd::simdrive {

/// One PDO as it is now.
struct PdoParameter {
  std::uint32_t cob_id_entry = can::kPdoInvalid;  ///< sub 1: bit 31 = not valid, bits 0..10 CAN-ID
  std::uint8_t transmission_type = can::kTransmissionEventProfile;
  std::uint16_t inhibit_100us = 0;
  std::uint16_t event_timer_ms = 0;
  std::uint8_t count = 0;
  std::array<can::MappedObject, can::kMaxMappedObjects> objects{};

  bool valid() const noexcept { return (cob_id_entry & can::kPdoInvalid) == 0; }
  std::uint16_t cob_id() const noexcept { return static_cast<std::uint16_t>(cob_id_entry & 0x7FF); }
  /// Mapping sub 1..count.
  std::span<const can::MappedObject> entries() const noexcept { return {objects.data(), count}; }
  /// The mapped bytes, sub 1..count.
  std::uint8_t length_bytes() const noexcept;
  /// Transmission type 0..240: on SYNC (RPDO: applied at the next SYNC).
  bool synchronous() const noexcept { return transmission_type <= can::kTransmissionMaxSyncDivider; }
};

class PdoParameters {
 public:
  PdoParameters(can::NodeId node, const StoredPdos& stored_rpdos, const StoredPdos& stored_tpdos) noexcept;

  /// Back to the stored values (reset communication, reset node).
  void restore() noexcept;

  static bool handles(std::uint16_t index) noexcept;
  /// Precondition: handles(object.index) and find_object admitted the sub-index.
  std::uint32_t read(can::ObjectAddress object) const noexcept;
  /// Precondition as read(); `data` has the object's size. `has_velocity_unit` as in
  /// check_mappable.
  std::optional<can::SdoAbortCode> write(can::ObjectAddress object, can::SdoData data, bool has_velocity_unit) noexcept;

  const std::array<PdoParameter, can::kMaxPdos>& rpdos() const noexcept { return rpdos_; }
  const std::array<PdoParameter, can::kMaxPdos>& tpdos() const noexcept { return tpdos_; }

 private:
  PdoParameter& pdo_of(std::uint16_t index, PdoDirection& direction) noexcept;

  std::array<PdoParameter, can::kMaxPdos> stored_rpdos_{};
  std::array<PdoParameter, can::kMaxPdos> stored_tpdos_{};
  std::array<PdoParameter, can::kMaxPdos> rpdos_{};
  std::array<PdoParameter, can::kMaxPdos> tpdos_{};
};

}  // namespace jointd::simdrive
