#include "hal/simdrive/pdo_parameters.hpp"

namespace jointd::simdrive {
namespace {

using can::SdoAbortCode;

constexpr std::uint32_t kCobIdReservedBits = 0x3FFFF800;  // bits 11..29
constexpr std::size_t kMaxPdoBits = 64;

/// CiA 301's restricted CAN-IDs (NMT, SYNC/EMCY, TIME, SDO, LSS, NMT error control), as
/// CANopenNode's CO_IS_RESTRICTED_CAN_ID has them.
constexpr bool restricted(std::uint16_t id) noexcept {
  return id <= 0x7F || (id >= 0x101 && id <= 0x180) || (id >= 0x581 && id <= 0x5FF) || (id >= 0x601 && id <= 0x67F) ||
         (id >= 0x6E0 && id <= 0x6FF) || id >= 0x701;
}

PdoParameter from_stored(const StoredPdo& s, std::uint16_t predefined_cob_id) noexcept {
  PdoParameter p;
  p.cob_id_entry = s.cob_id != 0 ? s.cob_id : predefined_cob_id;
  if (!s.valid) p.cob_id_entry |= can::kPdoInvalid;
  p.transmission_type = s.transmission_type;
  p.inhibit_100us = s.inhibit_100us;
  p.event_timer_ms = s.event_timer_ms;
  p.count = s.count;
  p.objects = s.objects;
  return p;
}

std::size_t bits_of(const PdoParameter& p, std::uint8_t count) noexcept {
  std::size_t bits = 0;
  for (std::uint8_t i = 0; i < count; ++i) bits += p.objects[i].bits;
  return bits;
}

}  // namespace

std::uint8_t PdoParameter::length_bytes() const noexcept {
  return static_cast<std::uint8_t>(bits_of(*this, count) / 8);
}

PdoParameters::PdoParameters(can::NodeId node, const StoredPdos& stored_rpdos,
                             const StoredPdos& stored_tpdos) noexcept {
  for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
    const auto offset = static_cast<std::uint16_t>(0x100 * k);
    stored_rpdos_[k] = from_stored(stored_rpdos[k], can::node_cob_id(static_cast<std::uint16_t>(0x200 + offset), node));
    stored_tpdos_[k] = from_stored(stored_tpdos[k], can::node_cob_id(static_cast<std::uint16_t>(0x180 + offset), node));
  }
  restore();
}

void PdoParameters::restore() noexcept {
  rpdos_ = stored_rpdos_;
  tpdos_ = stored_tpdos_;
}

bool PdoParameters::handles(std::uint16_t index) noexcept {
  return index >= object::kRpdoCommunication && index < object::kTpdoMapping + can::kMaxPdos &&
         (index & 0x1FF) < can::kMaxPdos;
}

PdoParameter& PdoParameters::pdo_of(std::uint16_t index, PdoDirection& direction) noexcept {
  direction = index < object::kTpdoCommunication ? PdoDirection::receive : PdoDirection::transmit;
  auto& set = direction == PdoDirection::receive ? rpdos_ : tpdos_;
  return set[index & 0x1FF];
}

std::uint32_t PdoParameters::read(can::ObjectAddress object) const noexcept {
  const auto& set = object.index < object::kTpdoCommunication ? rpdos_ : tpdos_;
  const PdoParameter& p = set[object.index & 0x1FF];
  const bool mapping = (object.index & 0x200) != 0;
  if (mapping) return object.sub_index == 0 ? p.count : p.objects[object.sub_index - 1u].entry();
  switch (object.sub_index) {
    case 0: return kPdoCommunicationEntries;
    case 1: return p.cob_id_entry;
    case 2: return p.transmission_type;
    case 3: return p.inhibit_100us;
    default: return p.event_timer_ms;
  }
}

std::optional<SdoAbortCode> PdoParameters::write(can::ObjectAddress object, can::SdoData data,
                                                 bool has_velocity_unit) noexcept {
  PdoDirection direction{};
  PdoParameter& p = pdo_of(object.index, direction);
  const std::uint32_t value = data.raw();
  const bool mapping = (object.index & 0x200) != 0;

  if (mapping) {
    if (p.valid() || (p.count != 0 && object.sub_index > 0)) return SdoAbortCode::unsupported_access;
    if (object.sub_index > 0) {
      const auto entry = can::MappedObject::from_entry(value);
      // CANopenNode accepts an all-zero entry (an unused sub-index).
      if (value != 0) {
        if (const auto refused = check_mappable(entry, direction, has_velocity_unit)) return refused;
      }
      p.objects[object.sub_index - 1u] = entry;
      return std::nullopt;
    }
    if (value > can::kMaxMappedObjects) return SdoAbortCode::pdo_length_exceeded;
    const auto count = static_cast<std::uint8_t>(value);
    for (std::uint8_t i = 0; i < count; ++i) {
      if (check_mappable(p.objects[i], direction, has_velocity_unit)) {
        return SdoAbortCode::object_not_mappable;
      }
    }
    if (bits_of(p, count) > kMaxPdoBits) return SdoAbortCode::pdo_length_exceeded;
    p.count = count;
    return std::nullopt;
  }

  switch (object.sub_index) {
    case 1: {
      const bool valid = (value & can::kPdoInvalid) == 0;
      const auto id = static_cast<std::uint16_t>(value & 0x7FF);
      if ((value & kCobIdReservedBits) != 0 || (valid && p.valid() && id != p.cob_id()) || (valid && restricted(id)) ||
          (valid && p.count == 0)) {
        return SdoAbortCode::invalid_value;
      }
      p.cob_id_entry = value & (can::kPdoInvalid | 0x7FFu);
      return std::nullopt;
    }
    case 2: {
      const auto type = static_cast<std::uint8_t>(value);
      if (type > can::kTransmissionMaxSyncDivider && type < can::kTransmissionEventManufacturer) {
        return SdoAbortCode::invalid_value;
      }
      p.transmission_type = type;
      return std::nullopt;
    }
    case 3:
      if (p.valid()) return SdoAbortCode::invalid_value;
      p.inhibit_100us = static_cast<std::uint16_t>(value);
      return std::nullopt;
    default: p.event_timer_ms = static_cast<std::uint16_t>(value); return std::nullopt;
  }
}

}  // namespace jointd::simdrive
