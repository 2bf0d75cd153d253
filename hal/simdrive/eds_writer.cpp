#include "hal/simdrive/eds_writer.hpp"

#include <cstdio>
#include <optional>
#include <sstream>
#include <vector>

#include "hal/can/cia402_objects.hpp"
#include "hal/can/hex_text.hpp"
#include "hal/simdrive/object_dictionary.hpp"

namespace jointd::simdrive {
namespace {

using can::hex;
using can::ObjectAddress;

// The objects whose values are signed (the dictionary knows sizes, not signedness).
constexpr ObjectAddress kSigned[] = {
    {object::kAbortConnectionOptionCode, 0},
    {object::kQuickStopOptionCode, 0},
    {object::kFaultReactionOptionCode, 0},
    can::cia402::kModesOfOperation,
    can::cia402::kModesOfOperationDisplay,
    can::cia402::kPositionActual,
    can::cia402::kVelocityActual,
    can::cia402::kTargetTorque,
    can::cia402::kTorqueActual,
    can::cia402::kInterpolationPeriodExponent,
};

std::string section_name(std::uint16_t index) {
  char b[8];
  std::snprintf(b, sizeof b, "%04X", index);
  return b;
}

std::uint16_t data_type(ObjectAddress a, const ObjectInfo& info) {
  if (info.size_bytes == 0) return 0x0009;  // VISIBLE_STRING
  bool is_signed = false;
  for (const ObjectAddress& s : kSigned) is_signed = is_signed || s == a;
  switch (info.size_bytes) {
    case 1: return is_signed ? 0x0002 : 0x0005;
    case 2: return is_signed ? 0x0003 : 0x0006;
    default: return is_signed ? 0x0004 : 0x0007;
  }
}

// The stored PDO's sub 1 with $NODEID for the predefined connection set's COB-ID.
std::string cob_id_default(const StoredPdo& p, std::uint16_t base) {
  const std::uint32_t invalid = p.valid ? 0 : can::kPdoInvalid;
  if (p.cob_id == 0) return "$NODEID+" + hex(invalid | base, 0);
  return hex(invalid | p.cob_id, 0);
}

// The profile's value of an object, where it has one.
std::optional<std::string> default_value(const DriveProfile& p, ObjectAddress a) {
  const std::uint16_t i = a.index;
  const std::uint8_t s = a.sub_index;
  const auto pdo = [&](std::uint16_t base) { return i >= base && i < base + can::kMaxPdos ? i - base : -1; };
  if (const int k = pdo(object::kRpdoCommunication); k >= 0) {
    const StoredPdo& r = p.rpdos[static_cast<std::size_t>(k)];
    if (s == 1) return cob_id_default(r, static_cast<std::uint16_t>(0x200 + 0x100 * k));
    if (s == 2) return std::to_string(r.transmission_type);
    if (s == 3) return std::to_string(r.inhibit_100us);
    if (s == 5) return std::to_string(r.event_timer_ms);
  }
  if (const int k = pdo(object::kTpdoCommunication); k >= 0) {
    const StoredPdo& t = p.tpdos[static_cast<std::size_t>(k)];
    if (s == 1) return cob_id_default(t, static_cast<std::uint16_t>(0x180 + 0x100 * k));
    if (s == 2) return std::to_string(t.transmission_type);
    if (s == 3) return std::to_string(t.inhibit_100us);
    if (s == 5) return std::to_string(t.event_timer_ms);
  }
  for (const auto& [base, pdos] :
       {std::pair{object::kRpdoMapping, &p.rpdos}, std::pair{object::kTpdoMapping, &p.tpdos}})
    if (const int k = pdo(base); k >= 0) {
      const StoredPdo& m = (*pdos)[static_cast<std::size_t>(k)];
      if (s == 0) return std::to_string(m.count);
      return hex(s <= m.count ? m.objects[s - 1u].entry() : 0u, 8);
    }
  if (a == ObjectAddress{object::kDeviceType, 0}) return hex(p.device_type, 8);
  if (a == ObjectAddress{object::kDeviceName, 0}) return p.device_name;
  if (a == ObjectAddress{object::kIdentity, 1}) return hex(p.vendor_id, 8);
  if (a == ObjectAddress{object::kIdentity, 2}) return hex(p.product_code, 8);
  if (a == ObjectAddress{object::kIdentity, 3}) return hex(p.revision, 8);
  if (i == object::kConsumerHeartbeat && s >= 1 && s <= kHeartbeatConsumers)
    return hex(p.heartbeat_consumers[s - 1u], 8);
  if (a == ObjectAddress{object::kSiUnitVelocity, 0}) return hex(p.velocity_unit, 8);
  if (a == ObjectAddress{object::kMaxTorque, 0}) return std::to_string(p.max_torque_permille);
  if (a == ObjectAddress{object::kQuickStopOptionCode, 0}) return std::to_string(p.quick_stop_option);
  if (a == ObjectAddress{object::kAbortConnectionOptionCode, 0}) return std::to_string(p.abort_connection_option);
  if (a == ObjectAddress{object::kSupportedDriveModes, 0}) return hex(p.supported_drive_modes, 8);
  return std::nullopt;
}

struct Found {
  std::uint8_t sub;
  ObjectInfo info;
};

void write_entry(std::ostream& out, const DriveProfile& p, const std::string& section, ObjectAddress a,
                 ObjectInfo info) {
  if (a == can::cia402::kMotorRatedTorque && p.rated_torque_written_by_master) info.access = Access::read_write;
  out << "[" << section << "]\n";
  out << "ParameterName=" << section << "\n";
  out << "ObjectType=0x7\n";
  out << "DataType=" << hex(data_type(a, info), 4) << "\n";
  out << "AccessType=" << (info.access == Access::read_only ? "ro" : "rw") << "\n";
  if (const auto v = default_value(p, a)) out << "DefaultValue=" << *v << "\n";
  out << "PDOMapping=" << (info.rx_mappable || info.tx_mappable ? 1 : 0) << "\n\n";
}

}  // namespace

std::string write_eds(const DriveProfile& p) {
  const bool velocity_unit = p.velocity_unit != 0;
  std::vector<std::uint16_t> indices;
  std::ostringstream objects;
  for (std::uint32_t index = 0x1000; index <= 0x6FFF; ++index) {
    const auto i = static_cast<std::uint16_t>(index);
    std::vector<Found> subs;
    for (unsigned s = 0; s <= 0xFE; ++s) {
      const Lookup l = find_object({i, static_cast<std::uint8_t>(s)}, velocity_unit);
      if (l.info)
        subs.push_back({static_cast<std::uint8_t>(s), *l.info});
      else if (s == 0 && l.missing == can::SdoAbortCode::object_does_not_exist)
        break;
    }
    if (subs.empty()) continue;
    indices.push_back(i);
    const std::string name = section_name(i);
    if (subs.size() == 1 && subs[0].sub == 0) {
      write_entry(objects, p, name, {i, 0}, subs[0].info);
      continue;
    }
    objects << "[" << name << "]\nParameterName=" << name << "\nObjectType=0x9\nSubNumber=" << subs.size() << "\n\n";
    for (const Found& f : subs) write_entry(objects, p, name + "sub" + std::to_string(f.sub), {i, f.sub}, f.info);
  }
  std::ostringstream out;
  out << "; The EDS of a jointd-simdrive drive (hal/simdrive/eds_writer.hpp), written by jointd-simdrive --write-eds.\n"
      << "[FileInfo]\nFileName=jointd-simdrive.eds\nFileVersion=1\nFileRevision=0\nEDSVersion=4.0\n"
      << "Description=" << p.device_name << "\nCreatedBy=jointd-simdrive\n\n"
      << "[DeviceInfo]\nVendorName=jointd-simdrive\nVendorNumber=" << hex(p.vendor_id, 8)
      << "\nProductName=" << p.device_name << "\nProductNumber=" << hex(p.product_code, 8)
      << "\nRevisionNumber=" << hex(p.revision, 8)
      << "\nBaudRate_1000=1\nSimpleBootUpSlave=1\nGranularity=8\nNrOfRXPDO=" << can::kMaxPdos
      << "\nNrOfTXPDO=" << can::kMaxPdos << "\nLSS_Supported=0\n\n"
      << "[DummyUsage]\nDummy0002=1\nDummy0003=1\nDummy0004=1\nDummy0005=1\nDummy0006=1\nDummy0007=1\n\n";
  const auto list = [&](const char* section, auto pick) {
    std::vector<std::uint16_t> chosen;
    for (const std::uint16_t i : indices)
      if (pick(i)) chosen.push_back(i);
    out << "[" << section << "]\nSupportedObjects=" << chosen.size() << "\n";
    for (std::size_t k = 0; k < chosen.size(); ++k) out << k + 1 << "=" << hex(chosen[k], 4) << "\n";
    out << "\n";
  };
  const auto mandatory = [](std::uint16_t i) {
    return i == object::kDeviceType || i == object::kErrorRegister || i == object::kIdentity;
  };
  list("MandatoryObjects", mandatory);
  list("OptionalObjects", [&](std::uint16_t i) { return !mandatory(i); });
  out << "[ManufacturerObjects]\nSupportedObjects=0\n\n" << objects.str();
  return out.str();
}

}  // namespace jointd::simdrive
