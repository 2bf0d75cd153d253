#include "hal/can/pdo_map.hpp"

#include <cstdio>

namespace jointd::can {

namespace {

namespace po = pdo_object;

// The ProcessData field an entry carries, or 0 for an object jointd does not know.
constexpr std::uint8_t field_of(const MappedObject& o) noexcept {
  if (o == po::kControlword) return static_cast<std::uint8_t>(ProcessField::controlword);
  if (o == po::kTargetTorque) return static_cast<std::uint8_t>(ProcessField::target_torque);
  if (o == po::kStatusword) return static_cast<std::uint8_t>(ProcessField::statusword);
  if (o == po::kPositionActual) return static_cast<std::uint8_t>(ProcessField::position_actual);
  if (o == po::kVelocityActual) return static_cast<std::uint8_t>(ProcessField::velocity_actual);
  if (o == po::kTorqueActual) return static_cast<std::uint8_t>(ProcessField::torque_actual);
  if (o == po::kModesOfOperationDisplay) return static_cast<std::uint8_t>(ProcessField::modes_of_operation_display);
  return 0;
}

// A known field's value as a mapping entry's raw bits (two's complement for the signed ones).
std::uint32_t raw_of_field(std::uint8_t field, const ProcessData& d) noexcept {
  switch (static_cast<ProcessField>(field)) {
    case ProcessField::controlword: return d.controlword;
    case ProcessField::target_torque: return static_cast<std::uint16_t>(d.target_torque_permille);
    case ProcessField::statusword: return d.statusword;
    case ProcessField::position_actual: return static_cast<std::uint32_t>(d.position_actual_inc);
    case ProcessField::velocity_actual: return static_cast<std::uint32_t>(d.velocity_actual);
    case ProcessField::torque_actual: return static_cast<std::uint16_t>(d.torque_actual_permille);
    case ProcessField::modes_of_operation_display: return static_cast<std::uint8_t>(d.modes_of_operation_display);
  }
  return 0;
}

void set_field(std::uint8_t field, std::uint32_t raw, ProcessData& d) noexcept {
  switch (static_cast<ProcessField>(field)) {
    case ProcessField::controlword: d.controlword = static_cast<std::uint16_t>(raw); break;
    case ProcessField::target_torque: d.target_torque_permille = static_cast<std::int16_t>(raw); break;
    case ProcessField::statusword: d.statusword = static_cast<std::uint16_t>(raw); break;
    case ProcessField::position_actual: d.position_actual_inc = static_cast<std::int32_t>(raw); break;
    case ProcessField::velocity_actual: d.velocity_actual = static_cast<std::int32_t>(raw); break;
    case ProcessField::torque_actual: d.torque_actual_permille = static_cast<std::int16_t>(raw); break;
    case ProcessField::modes_of_operation_display: d.modes_of_operation_display = static_cast<std::int8_t>(raw); break;
  }
}

// The width (bits) of a known object's type; 0 for an object jointd does not know.
constexpr std::uint8_t type_bits(std::uint16_t index, std::uint8_t sub) noexcept {
  for (const MappedObject& o : {po::kControlword, po::kTargetTorque, po::kStatusword, po::kPositionActual,
                                po::kVelocityActual, po::kTorqueActual, po::kModesOfOperationDisplay})
    if (o.index == index && o.sub_index == sub) return o.bits;
  return 0;
}

std::string entry_text(const MappedObject& o) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X (%u bits)", o.index, o.sub_index, o.bits);
  return buf;
}

std::string cob_text(std::uint16_t cob_id) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03X", cob_id);
  return buf;
}

PdoLayout make_layout(std::uint16_t cob_id, std::initializer_list<MappedObject> objects) noexcept {
  PdoLayout l{.cob_id = cob_id};
  for (const MappedObject& o : objects) l.add(o);
  return l;
}

}  // namespace

std::uint8_t PdoLayout::dlc() const noexcept {
  unsigned bits = 0;
  for (const MappedObject& o : entries()) bits += o.bits;
  return static_cast<std::uint8_t>(bits / 8);
}

bool PdoLayout::maps(std::uint16_t index) const noexcept {
  for (const MappedObject& o : entries())
    if (o.index == index) return true;
  return false;
}

bool PdoLayout::add(MappedObject object) noexcept {
  if (count >= kMaxMappedObjects) return false;
  objects[count++] = object;
  return true;
}

ProcessFields fields_of(const PdoLayout& layout) noexcept {
  ProcessFields f = 0;
  for (const MappedObject& o : layout.entries()) f = static_cast<ProcessFields>(f | field_of(o));
  return f;
}

Frame pack_pdo(const PdoLayout& layout, const ProcessData& data) noexcept {
  Frame f{.cob_id = layout.cob_id, .dlc = layout.dlc()};
  pack_entries(layout.entries(), f.data, [&](const MappedObject& o) noexcept {
    const std::uint8_t field = field_of(o);
    return field != 0 ? raw_of_field(field, data) : 0u;
  });
  return f;
}

Decoded<ProcessFields> unpack_pdo(const PdoLayout& layout, const Frame& frame, ProcessData& data) noexcept {
  if (const DecodeStatus s = check_frame(frame, layout.cob_id, layout.dlc()); s != DecodeStatus::ok) return s;
  ProcessFields read = 0;
  unpack_entries(layout.entries(), frame.data, [&](const MappedObject& o, std::uint32_t raw) noexcept {
    if (const std::uint8_t field = field_of(o)) {
      set_field(field, raw, data);
      read = static_cast<ProcessFields>(read | field);
    }
  });
  return read;
}

std::optional<std::string> check_layout(const PdoLayout& layout) {
  if (layout.cob_id < 0x181 || layout.cob_id > 0x57F)
    return "COB-ID " + cob_text(layout.cob_id) + " is outside the PDO range 0x181..0x57F";
  if (layout.count == 0) return "PDO " + cob_text(layout.cob_id) + " maps no object";
  if (layout.count > kMaxMappedObjects) return "PDO " + cob_text(layout.cob_id) + " maps more than 8 objects";
  const std::uint8_t t = layout.transmission_type;
  if (t == 0 || (t > kTransmissionMaxSyncDivider && t < kTransmissionEventManufacturer))
    return "PDO " + cob_text(layout.cob_id) + ": transmission type " + std::to_string(t) +
           " is not 1..240 (every n-th SYNC) or 254/255 (event-driven)";
  unsigned bits = 0;
  ProcessFields seen = 0;
  for (const MappedObject& o : layout.entries()) {
    if (o.bits != 8 && o.bits != 16 && o.bits != 32)
      return "PDO " + cob_text(layout.cob_id) + ": entry " + entry_text(o) + " is not 8, 16 or 32 bits";
    if (const std::uint8_t want = type_bits(o.index, o.sub_index); want != 0 && want != o.bits)
      return "PDO " + cob_text(layout.cob_id) + ": entry " + entry_text(o) + " has the wrong width: the object is " +
             std::to_string(want) + " bits";
    if (const std::uint8_t field = field_of(o)) {
      if (seen & field) return "PDO " + cob_text(layout.cob_id) + ": entry " + entry_text(o) + " is mapped twice";
      seen = static_cast<ProcessFields>(seen | field);
    }
    bits += o.bits;
  }
  if (bits > 64)
    return "PDO " + cob_text(layout.cob_id) + " maps " + std::to_string(bits) + " bits: a CAN frame carries 64";
  return std::nullopt;
}

std::optional<std::string> check_rpdo_layout(const PdoLayout& layout) {
  if (auto e = check_layout(layout)) return e;
  for (const MappedObject& o : layout.entries())
    if (o != po::kControlword && o != po::kTargetTorque)
      return "RPDO " + cob_text(layout.cob_id) + ": entry " + entry_text(o) +
             " is not controlword 0x6040 or target torque 0x6071 (jointd would write it as zero)";
  return std::nullopt;
}

PdoLayout default_rpdo1(NodeId node) noexcept {
  return make_layout(rpdo1_cob_id(node), {po::kControlword, po::kTargetTorque});
}
PdoLayout default_tpdo1(NodeId node) noexcept {
  return make_layout(tpdo1_cob_id(node), {po::kStatusword, po::kPositionActual, po::kTorqueActual});
}
PdoLayout default_tpdo2(NodeId node) noexcept {
  return make_layout(tpdo2_cob_id(node), {po::kVelocityActual, po::kModesOfOperationDisplay});
}

ProcessFields PdoMapping::tx_fields() const noexcept {
  ProcessFields f = 0;
  for (const PdoLayout& l : tx()) f = static_cast<ProcessFields>(f | fields_of(l));
  return f;
}

PdoMapping default_mapping(NodeId node) noexcept {
  PdoMapping m;
  m.rpdos[0] = default_rpdo1(node);
  m.rpdo_count = 1;
  m.tpdos[0] = default_tpdo1(node);
  m.tpdos[1] = default_tpdo2(node);
  m.tpdo_count = 2;
  return m;
}

PdoMapping compact_mapping(NodeId node) noexcept {
  PdoMapping m;
  m.rpdos[0] = make_layout(rpdo1_cob_id(node), {po::kTargetTorque});
  m.rpdos[1] = make_layout(node_cob_id(0x300, node), {po::kControlword});
  m.rpdos[1].transmission_type = kTransmissionEventProfile;
  m.rpdo_count = 2;
  m.tpdos[0] = make_layout(tpdo1_cob_id(node), {po::kPositionActual, po::kVelocityActual});
  m.tpdos[1] = make_layout(tpdo2_cob_id(node), {po::kStatusword});
  m.tpdos[1].transmission_type = kTransmissionEventProfile;
  m.tpdo_count = 2;
  return m;
}

std::optional<std::string> check_mapping(const PdoMapping& mapping) {
  if (mapping.rpdo_count == 0 || mapping.rpdo_count > kMaxPdos) return std::string("the mapping needs 1..4 RPDOs");
  if (mapping.tpdo_count == 0 || mapping.tpdo_count > kMaxPdos) return std::string("the mapping needs 1..4 TPDOs");
  ProcessFields rx = 0, tx = 0;
  for (const PdoLayout& l : mapping.rx()) {
    if (auto e = check_rpdo_layout(l)) return e;
    if (rx & fields_of(l)) return "RPDO " + cob_text(l.cob_id) + " maps an object another RPDO maps already";
    rx = static_cast<ProcessFields>(rx | fields_of(l));
  }
  for (const PdoLayout& l : mapping.tx()) {
    if (auto e = check_layout(l)) return e;
    if (tx & fields_of(l)) return "TPDO " + cob_text(l.cob_id) + " maps an object another TPDO maps already";
    tx = static_cast<ProcessFields>(tx | fields_of(l));
  }
  if (!has(rx, ProcessField::controlword) || !has(rx, ProcessField::target_torque))
    return std::string("the RPDOs must carry controlword 0x6040 and target torque 0x6071");
  if (!has(tx, ProcessField::statusword) || !has(tx, ProcessField::position_actual))
    return std::string("the TPDOs must carry statusword 0x6041 and position actual 0x6064");
  for (std::size_t i = 0; i < mapping.rpdo_count + mapping.tpdo_count; ++i)
    for (std::size_t j = i + 1; j < mapping.rpdo_count + mapping.tpdo_count; ++j) {
      const PdoLayout& a = i < mapping.rpdo_count ? mapping.rpdos[i] : mapping.tpdos[i - mapping.rpdo_count];
      const PdoLayout& b = j < mapping.rpdo_count ? mapping.rpdos[j] : mapping.tpdos[j - mapping.rpdo_count];
      if (a.cob_id == b.cob_id) return "two PDOs use COB-ID " + cob_text(a.cob_id);
    }
  return std::nullopt;
}

}  // namespace jointd::can
