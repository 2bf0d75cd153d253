#include "hal/can/eds_check.hpp"

#include <cstdio>

#include "hal/can/cia402_objects.hpp"

namespace jointd::can {
namespace {

constexpr std::uint16_t kRpdoCommunication = 0x1400;
constexpr std::uint16_t kRpdoMappingBase = 0x1600;
constexpr std::uint16_t kTpdoCommunication = 0x1800;
constexpr std::uint16_t kTpdoMappingBase = 0x1A00;

std::string hex4(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04X", v & 0xFFFFu);
  return b;
}

std::string address(std::uint16_t index, std::uint8_t sub) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04X:%02X", index, sub);
  return b;
}

// The section an entry has or would have: [6041] for a VAR, [1A00sub1] for a sub-index.
std::string section_of(const Eds& eds, std::uint16_t index, std::uint8_t sub) {
  if (const EdsEntry* e = eds.find(index, sub)) return "[" + e->section + "]";
  if (sub == 0 && !eds.find(index, 1)) return "[" + hex4(index) + "]";
  return "[" + hex4(index) + "sub" + std::to_string(sub) + "]";
}

std::string named(const EdsEntry& e) { return "[" + e.section + "]" + (e.name.empty() ? "" : " '" + e.name + "'"); }

struct Direction {
  const char* name;  // "RPDO" or "TPDO"
  std::uint16_t communication;
  std::uint16_t mapping;
  bool receive;
};
constexpr Direction kRx{"RPDO", kRpdoCommunication, kRpdoMappingBase, true};
constexpr Direction kTx{"TPDO", kTpdoCommunication, kTpdoMappingBase, false};

void check_entry(const Eds& eds, const Direction& d, std::size_t pdo, std::size_t k, MappedObject o,
                 std::vector<std::string>& errors) {
  const std::string where =
      eds.file + ": " + d.name + std::to_string(pdo + 1) + " entry " + std::to_string(k + 1) + " " +
      section_of(eds, static_cast<std::uint16_t>(d.mapping + pdo), static_cast<std::uint8_t>(k + 1)) + " maps " +
      address(o.index, o.sub_index) + " (" + std::to_string(o.bits) + " bits): ";
  if (d.receive && o.sub_index == 0 && o.index >= 0x0002 && o.index <= 0x0007) {
    if (data_type_bits(o.index) != o.bits)
      errors.push_back(where + "a dummy of data type " + address(o.index, 0).substr(0, 6) + " is " +
                       std::to_string(data_type_bits(o.index)) + " bits");
    return;
  }
  const EdsEntry* e = eds.find(o.index, o.sub_index);
  if (!e) {
    errors.push_back(where + "the EDS has no " + section_of(eds, o.index, o.sub_index) +
                     "; expected the object the drive maps");
    return;
  }
  if (!e->pdo_mapping) errors.push_back(where + named(*e) + " is not PDO-mappable (PDOMapping=0)");
  if (data_type_bits(e->data_type) != o.bits)
    errors.push_back(where + named(*e) + " is " + std::to_string(data_type_bits(e->data_type)) + " bits (DataType 0x" +
                     hex4(e->data_type) + ")");
  if (d.receive && !writable(e->access))
    errors.push_back(where + named(*e) + " is AccessType=" + std::string(to_string(e->access)) +
                     "; an RPDO's object must be writable (rw, rww, rwr or wo)");
  if (!d.receive && !readable(e->access))
    errors.push_back(where + named(*e) + " is AccessType=" + std::string(to_string(e->access)) +
                     "; a TPDO's object must be readable (ro, const, rw, rwr or rww)");
}

// The PDO's communication sub 1 and 2 and mapping subs 0..count: present and writable.
void check_pdo_objects(const Eds& eds, const Direction& d, std::size_t pdo, std::size_t count,
                       std::vector<std::string>& errors) {
  const std::string which = std::string(d.name) + std::to_string(pdo + 1);
  auto need = [&](std::uint16_t index, std::uint8_t sub, const char* what) {
    const EdsEntry* e = eds.find(index, sub);
    if (!e)
      errors.push_back(eds.file + ": " + which + " needs " + section_of(eds, index, sub) + " (" + what +
                       "), which the EDS does not have");
    else if (!writable(e->access))
      errors.push_back(eds.file + ": " + which + ": " + named(*e) + " (" + what +
                       ") is AccessType=" + std::string(to_string(e->access)) + "; jointd writes it (expected rw)");
  };
  need(static_cast<std::uint16_t>(d.communication + pdo), 1, "COB-ID");
  need(static_cast<std::uint16_t>(d.communication + pdo), 2, "transmission type");
  need(static_cast<std::uint16_t>(d.mapping + pdo), 0, "number of mapped objects");
  for (std::size_t k = 0; k < count; ++k)
    need(static_cast<std::uint16_t>(d.mapping + pdo), static_cast<std::uint8_t>(k + 1), "mapping entry");
}

void check_direction(const Eds& eds, const Direction& d, std::span<const PdoLayout> pdos, std::uint8_t supported,
                     std::vector<std::string>& errors) {
  if (pdos.size() > supported)
    errors.push_back(eds.file + ": the mapping uses " + std::to_string(pdos.size()) + " " + d.name +
                     "s; [DeviceInfo] " + (d.receive ? "NrOfRXPDO" : "NrOfTXPDO") + "=" + std::to_string(supported));
  for (std::size_t p = 0; p < pdos.size(); ++p) {
    check_pdo_objects(eds, d, p, pdos[p].count, errors);
    for (std::size_t k = 0; k < pdos[p].count; ++k) check_entry(eds, d, p, k, pdos[p].objects[k], errors);
  }
}

}  // namespace

EdsReview check_against_eds(const Eds& eds, const DriveSetup& setup, const EdsWrites& writes) {
  EdsReview r;
  check_direction(eds, kRx, setup.mapping.rx(), eds.rx_pdos, r.errors);
  check_direction(eds, kTx, setup.mapping.tx(), eds.tx_pdos, r.errors);
  const struct {
    ObjectAddress object;
    const char* what;
  } required[] = {
      {cia301::kDeviceType, "device type: the profile is checked"},
      {cia402::kControlword, "controlword"},
      {cia402::kStatusword, "statusword"},
      {cia402::kModesOfOperation, "modes of operation: CST is written"},
      {cia402::kModesOfOperationDisplay, "modes of operation display: read until it shows CST"},
      {cia402::kMotorRatedTorque, "motor rated torque: the torque unit"},
  };
  for (const auto& [o, what] : required)
    if (!eds.find(o.index, o.sub_index))
      r.errors.push_back(eds.file + ": no " + section_of(eds, o.index, o.sub_index) + " (" +
                         address(o.index, o.sub_index) + ", " + what +
                         "); expected in every CiA 402 drive jointd commissions");

  struct Optional {
    ObjectAddress object;
    bool written;
    const char* consequence;  // of jointd not writing it
  };
  const Optional optional[] = {
      {cia402::kInterpolationPeriodValue, true, "the drive keeps its interpolation period"},
      {cia402::kInterpolationPeriodExponent, true, "the drive keeps its interpolation period's exponent"},
      {cia301::kCommunicationCyclePeriod, true,
       "the drive keeps its communication cycle period (no SYNC watchdog from jointd's period)"},
      {cia301::kEmcyInhibitTime, true, "the drive keeps its EMCY inhibit time"},
      {cia301::kConsumerHeartbeat1, writes.heartbeat_consumer,
       "the drive keeps its heartbeat consumer: it does not watch jointd"},
      {cia402::kAbortConnectionOptionCode, writes.heartbeat_consumer, "the drive keeps its reaction to a lost master"},
      {cia301::kProducerHeartbeatTime, writes.heartbeat_producer, "the drive sends no heartbeat jointd can watch"},
      {cia301::kSyncCounterOverflow, writes.sync_counter, "the drive keeps its SYNC counter setting"},
      {cia402::kMaxTorque, setup.write_max_torque,
       "the drive keeps its max torque (only jointd's saturation limits the torque)"},
      {cia402::kQuickStopOptionCode, setup.quick_stop_option_code.has_value(), "the drive keeps its quick stop option"},
      {cia402::kSiUnitVelocity, setup.velocity_source == VelocitySource::read_60a9,
       "0x606C is taken in drive.velocity_unit"},
  };
  for (const Optional& o : optional) {
    if (!o.written) continue;
    const EdsEntry* e = eds.find(o.object.index, o.object.sub_index);
    const std::string at = address(o.object.index, o.object.sub_index);
    if (!e)
      r.notes.push_back(eds.file + ": no " + section_of(eds, o.object.index, o.object.sub_index) + " (" + at +
                        "): " + o.consequence);
    else if (o.object == cia402::kSiUnitVelocity ? !readable(e->access) : !writable(e->access))
      r.notes.push_back(eds.file + ": " + named(*e) + " (" + at +
                        ") is AccessType=" + std::string(to_string(e->access)) + ": " + o.consequence);
  }
  if (!eds.find(cia402::kSupportedDriveModes.index, 0))
    r.notes.push_back(eds.file +
                      ": no [6502] (supported drive modes): CST support is not confirmed before 0x6060 = 10");
  // A drive that ships with 0x6076 = 0 (its motor data not yet written) refuses commissioning
  // unless jointd writes it: said here, before the bus.
  if (setup.rated_torque_mnm == 0)
    if (const EdsEntry* e = eds.find(cia402::kMotorRatedTorque.index, 0);
        e && !e->default_value.empty() && e->default_value.find_first_not_of("0xX") == std::string::npos)
      r.notes.push_back(eds.file + ": " + named(*e) + " has DefaultValue=" + e->default_value +
                        ": a drive that still holds it is refused at start (motor rated torque 0); give "
                        "drive.rated_torque_mnm, the motor's rated torque in mN·m");
  if (setup.rated_torque_mnm > 0)
    if (const EdsEntry* e = eds.find(cia402::kMotorRatedTorque.index, 0); e && !writable(e->access))
      r.notes.push_back(eds.file + ": " + named(*e) + " is AccessType=" + std::string(to_string(e->access)) +
                        ": drive.rated_torque_mnm is not written, the drive's own value is read");
  return r;
}

namespace {

std::string line(const char* dir, std::size_t pdo, std::uint32_t cob, std::uint32_t type,
                 const std::vector<MappedObject>& objects) {
  std::string s = std::string(dir) + std::to_string(pdo + 1) + " 0x" + hex4(cob & 0x7FFu).substr(1) + " type " +
                  std::to_string(type) + ":";
  for (const MappedObject& o : objects) s += " " + address(o.index, o.sub_index) + "/" + std::to_string(o.bits);
  return s;
}

}  // namespace

std::vector<std::string> describe_eds_default_mapping(const Eds& eds, NodeId node) {
  std::vector<std::string> lines;
  for (const Direction& d : {kRx, kTx}) {
    for (std::size_t p = 0; p < kMaxPdos; ++p) {
      const auto comm = static_cast<std::uint16_t>(d.communication + p);
      const auto map = static_cast<std::uint16_t>(d.mapping + p);
      const EdsEntry* cob = eds.find(comm, 1);
      if (!cob) continue;
      const auto cob_id = default_number(cob->default_value, node);
      if (!cob_id || (*cob_id & kPdoInvalid) != 0) continue;
      const EdsEntry* type = eds.find(comm, 2);
      const auto t = type ? default_number(type->default_value, node) : std::nullopt;
      const EdsEntry* count = eds.find(map, 0);
      const auto n = count ? default_number(count->default_value, node) : std::nullopt;
      std::vector<MappedObject> objects;
      for (std::uint32_t k = 1; n && k <= *n && k <= 0x40; ++k) {
        const EdsEntry* e = eds.find(map, static_cast<std::uint8_t>(k));
        const auto v = e ? default_number(e->default_value, node) : std::nullopt;
        if (v) objects.push_back(MappedObject::from_entry(*v));
      }
      lines.push_back(line(d.name, p, *cob_id, t.value_or(0), objects));
    }
  }
  return lines;
}

std::vector<std::string> describe_mapping(const PdoMapping& mapping) {
  std::vector<std::string> lines;
  for (const auto& [name, pdos] : {std::pair{"RPDO", mapping.rx()}, std::pair{"TPDO", mapping.tx()}})
    for (std::size_t p = 0; p < pdos.size(); ++p)
      lines.push_back(line(name, p, pdos[p].cob_id, pdos[p].transmission_type,
                           std::vector<MappedObject>(pdos[p].entries().begin(), pdos[p].entries().end())));
  return lines;
}

}  // namespace jointd::can
