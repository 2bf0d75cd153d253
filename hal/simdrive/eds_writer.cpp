#include "hal/simdrive/eds_writer.hpp"

#include <cstdio>
#include <sstream>
#include <tuple>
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

// Each entry's DefaultValue: what the drive holds after a reset node (SimDrive's reset values),
// node-dependent values with $NODEID. Process values (statusword, actual values) are 0, as
// vendors' EDS give them.
std::string default_value(const DriveProfile& p, const EdsNodeValues& node, ObjectAddress a) {
  const std::uint16_t i = a.index;
  const std::uint8_t s = a.sub_index;
  const auto pdo = [&](std::uint16_t base) { return i >= base && i < base + can::kMaxPdos ? i - base : -1; };
  for (const auto& [base, pdos, cob_base] : {std::tuple{object::kRpdoCommunication, &p.rpdos, 0x200},
                                             std::tuple{object::kTpdoCommunication, &p.tpdos, 0x180}})
    if (const int k = pdo(base); k >= 0) {
      const StoredPdo& c = (*pdos)[static_cast<std::size_t>(k)];
      if (s == 0) return std::to_string(kPdoCommunicationEntries);
      if (s == 1) return cob_id_default(c, static_cast<std::uint16_t>(cob_base + 0x100 * k));
      if (s == 2) return std::to_string(c.transmission_type);
      if (s == 3) return std::to_string(c.inhibit_100us);
      if (s == 5) return std::to_string(c.event_timer_ms);
    }
  for (const auto& [base, pdos] :
       {std::pair{object::kRpdoMapping, &p.rpdos}, std::pair{object::kTpdoMapping, &p.tpdos}})
    if (const int k = pdo(base); k >= 0) {
      const StoredPdo& m = (*pdos)[static_cast<std::size_t>(k)];
      if (s == 0) return std::to_string(m.count);
      return hex(s <= m.count ? m.objects[s - 1u].entry() : 0u, 8);
    }
  if (i == object::kIdentity) {
    switch (s) {
      case 0: return std::to_string(kIdentityEntries);
      case 1: return hex(p.vendor_id, 8);
      case 2: return hex(p.product_code, 8);
      case 3: return hex(p.revision, 8);
      default: return "$NODEID";  // the serial number is the node-ID
    }
  }
  if (i == object::kConsumerHeartbeat) {
    if (s == 0) return std::to_string(kHeartbeatConsumers);
    return hex(p.heartbeat_consumers[s - 1u], 8);
  }
  if (i == object::kInterpolationTimePeriod) return s == 0 ? "2" : s == 1 ? "1" : "-3";  // 1 × 10^-3 s
  if (a == ObjectAddress{object::kDeviceType, 0}) return hex(p.device_type, 8);
  if (a == ObjectAddress{object::kDeviceName, 0}) return p.device_name;
  if (a == ObjectAddress{object::kHeartbeatTime, 0}) return std::to_string(node.heartbeat_ms);
  if (a == ObjectAddress{object::kSiUnitVelocity, 0}) return hex(p.velocity_unit, 8);
  if (a == ObjectAddress{object::kMaxTorque, 0}) return std::to_string(p.max_torque_permille);
  if (a == ObjectAddress{object::kQuickStopOptionCode, 0}) return std::to_string(p.quick_stop_option);
  if (a == ObjectAddress{object::kAbortConnectionOptionCode, 0}) return std::to_string(p.abort_connection_option);
  if (a == ObjectAddress{object::kFaultReactionOptionCode, 0}) return std::to_string(kFaultReactionOptionCoast);
  if (a == ObjectAddress{object::kSupportedDriveModes, 0}) return hex(p.supported_drive_modes, 8);
  if (a == can::cia402::kMotorRatedTorque)  // mN·m; 0 until written where the master must write it
    return std::to_string(p.rated_torque_written_by_master ? 0u : node.rated_torque_mnm);
  return "0";  // 0x1001, 0x1003, 0x1006, 0x1019, 0x6040, 0x6060, 0x6071 and the process values
}

// ParameterName: the object's name in CiA 301 / 402.
std::string parameter_name(std::uint16_t i) {
  const auto pdo = [&](std::uint16_t base) { return std::to_string(i - base + 1); };
  if (i >= object::kRpdoCommunication && i < object::kRpdoCommunication + can::kMaxPdos)
    return "RPDO " + pdo(object::kRpdoCommunication) + " communication parameter";
  if (i >= object::kRpdoMapping && i < object::kRpdoMapping + can::kMaxPdos)
    return "RPDO " + pdo(object::kRpdoMapping) + " mapping parameter";
  if (i >= object::kTpdoCommunication && i < object::kTpdoCommunication + can::kMaxPdos)
    return "TPDO " + pdo(object::kTpdoCommunication) + " communication parameter";
  if (i >= object::kTpdoMapping && i < object::kTpdoMapping + can::kMaxPdos)
    return "TPDO " + pdo(object::kTpdoMapping) + " mapping parameter";
  switch (i) {
    case object::kDeviceType: return "Device type";
    case object::kErrorRegister: return "Error register";
    case object::kErrorHistory: return "Pre-defined error field";
    case object::kCommunicationCyclePeriod: return "Communication cycle period";
    case object::kDeviceName: return "Manufacturer device name";
    case object::kConsumerHeartbeat: return "Consumer heartbeat time";
    case object::kHeartbeatTime: return "Producer heartbeat time";
    case object::kIdentity: return "Identity object";
    case object::kSyncCounterOverflow: return "Synchronous counter overflow value";
    case object::kAbortConnectionOptionCode: return "Abort connection option code";
    case 0x6040: return "Controlword";
    case 0x6041: return "Statusword";
    case object::kQuickStopOptionCode: return "Quick stop option code";
    case object::kFaultReactionOptionCode: return "Fault reaction option code";
    case 0x6060: return "Modes of operation";
    case 0x6061: return "Modes of operation display";
    case 0x6064: return "Position actual value";
    case 0x606C: return "Velocity actual value";
    case 0x6071: return "Target torque";
    case object::kMaxTorque: return "Max torque";
    case 0x6076: return "Motor rated torque";
    case 0x6077: return "Torque actual value";
    case object::kSiUnitVelocity: return "SI unit velocity";
    case object::kInterpolationTimePeriod: return "Interpolation time period";
    case object::kSupportedDriveModes: return "Supported drive modes";
    default: return section_name(i);
  }
}

// A RECORD's or ARRAY's entry: sub 0 is the highest sub-index (CiA 301), the others by number.
std::string sub_name(std::uint16_t i, std::uint8_t s) {
  if (s == 0) return "Highest sub-index supported";
  const bool communication = (i >= object::kRpdoCommunication && i < object::kRpdoCommunication + can::kMaxPdos) ||
                             (i >= object::kTpdoCommunication && i < object::kTpdoCommunication + can::kMaxPdos);
  if (communication) {
    switch (s) {
      case 1: return "COB-ID";
      case 2: return "Transmission type";
      case 3: return "Inhibit time";
      case 5: return "Event timer";
      default: break;
    }
  }
  if (i == object::kIdentity) {
    switch (s) {
      case 1: return "Vendor-ID";
      case 2: return "Product code";
      case 3: return "Revision number";
      default: return "Serial number";
    }
  }
  if (i == object::kInterpolationTimePeriod)
    return s == 1 ? "Interpolation time period value" : "Interpolation time index";
  if (i == object::kConsumerHeartbeat) return "Consumer heartbeat time " + std::to_string(s);
  if (i == object::kErrorHistory) return "Standard error field " + std::to_string(s);
  return "Mapped object " + std::to_string(s);  // 0x1600+k, 0x1A00+k
}

struct Found {
  std::uint8_t sub;
  ObjectInfo info;
};

void write_entry(std::ostream& out, const DriveProfile& p, const EdsNodeValues& node, const std::string& section,
                 const std::string& name, ObjectAddress a, ObjectInfo info) {
  if (a == can::cia402::kMotorRatedTorque && p.rated_torque_written_by_master) info.access = Access::read_write;
  out << "[" << section << "]\n";
  out << "ParameterName=" << name << "\n";
  out << "ObjectType=0x7\n";
  out << "DataType=" << hex(data_type(a, info), 4) << "\n";
  out << "AccessType=" << (info.access == Access::read_only ? "ro" : "rw") << "\n";
  out << "DefaultValue=" << default_value(p, node, a) << "\n";
  out << "PDOMapping=" << (info.rx_mappable || info.tx_mappable ? 1 : 0) << "\n\n";
}

}  // namespace

std::string write_eds(const DriveProfile& p, const EdsNodeValues& node) {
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
      write_entry(objects, p, node, name, parameter_name(i), {i, 0}, subs[0].info);
      continue;
    }
    // 0x1003 and 0x1016 are ARRAYs (every entry one type), the others RECORDs.
    const bool array = i == object::kErrorHistory || i == object::kConsumerHeartbeat;
    objects << "[" << name << "]\nParameterName=" << parameter_name(i) << "\nObjectType=" << (array ? "0x8" : "0x9")
            << "\nSubNumber=" << subs.size() << "\n\n";
    for (const Found& f : subs)
      write_entry(objects, p, node, name + "sub" + std::to_string(f.sub), sub_name(i, f.sub), {i, f.sub}, f.info);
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
