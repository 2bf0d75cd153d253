#include "hal/can/drive_readback.hpp"

#include <algorithm>
#include <cstdio>

#include "hal/can/cia402_objects.hpp"
#include "hal/can/hex_text.hpp"
#include "hal/can/sdo_abort.hpp"

namespace jointd::can {

namespace {

std::string address(std::uint16_t index, std::uint8_t sub) { return hex(index, 4) + ":" + hex(sub, 2).substr(2); }

/// "0x6064:00/32", as describe_mapping prints an entry.
std::string entry_text(std::uint32_t entry) {
  const MappedObject o = MappedObject::from_entry(entry);
  return address(o.index, o.sub_index) + "/" + std::to_string(o.bits);
}

constexpr std::array<const char*, 4> kIdentityNames = {"vendor-ID", "product code", "revision number", "serial number"};

IdentityEntry read_identity(SdoClient& sdo, NodeId n, std::uint8_t sub) {
  IdentityEntry e;
  e.sub_index = sub;
  e.name = kIdentityNames[sub - 1];
  try {
    e.value = sdo.read_as<std::uint32_t>(n, {0x1018, sub});
  } catch (const SdoAbortError& a) {
    e.note = a.code() == SdoAbortCode::object_does_not_exist || a.code() == SdoAbortCode::sub_index_does_not_exist
                 ? "absent"
                 : "not read (abort " + hex(static_cast<std::uint32_t>(a.code()), 8) + ")";
  } catch (const CanError&) {
    e.note = "not read (no valid answer)";
  }
  return e;
}

/// One PDO read back into `held`, its differences from `written` appended.
void read_pdo(SdoClient& sdo, NodeId n, std::uint16_t communication, std::uint16_t mapping, const PdoLayout& written,
              PdoLayout& held, std::vector<std::string>& differences) {
  const auto cob = sdo.read_as<std::uint32_t>(n, {communication, cia301::kPdoCobId});
  held.cob_id = static_cast<std::uint16_t>(cob & 0x7FF);
  // Bit 30 (no RTR) is the drive's own, kept as it was: everything else is what was written.
  if ((cob & ~cia301::kPdoNoRtr) != written.cob_id)
    differences.push_back(address(communication, cia301::kPdoCobId) + " (COB-ID) reads " + hex(cob, 8) +
                          ((cob & kPdoInvalid) != 0 ? " (not valid)" : "") + ", written " + hex(written.cob_id, 8));
  held.transmission_type = sdo.read_as<std::uint8_t>(n, {communication, cia301::kPdoTransmissionType});
  if (held.transmission_type != written.transmission_type)
    differences.push_back(address(communication, cia301::kPdoTransmissionType) + " (transmission type) reads " +
                          std::to_string(held.transmission_type) + ", written " +
                          std::to_string(written.transmission_type));
  const auto count = sdo.read_as<std::uint8_t>(n, {mapping, cia301::kPdoMappingCount});
  if (count != written.count)
    differences.push_back(address(mapping, cia301::kPdoMappingCount) + " (entries) reads " + std::to_string(count) +
                          ", written " + std::to_string(written.count));
  held.count = static_cast<std::uint8_t>(std::min<std::size_t>(count, kMaxMappedObjects));
  for (std::uint8_t i = 0; i < held.count; ++i) {
    const auto sub = static_cast<std::uint8_t>(i + 1);
    const auto entry = sdo.read_as<std::uint32_t>(n, {mapping, sub});
    held.objects[i] = MappedObject::from_entry(entry);
    if (i < written.count && entry != written.objects[i].entry())
      differences.push_back(address(mapping, sub) + " reads " + hex(entry, 8) + " (" + entry_text(entry) +
                            "), written " + hex(written.objects[i].entry(), 8) + " (" +
                            entry_text(written.objects[i].entry()) + ")");
  }
}

}  // namespace

DriveReadBack read_back(SdoClient& sdo, const DriveSetup& setup) {
  const NodeId n = setup.node;
  DriveReadBack r;
  for (std::size_t i = 0; i < r.identity.size(); ++i)
    r.identity[i] = read_identity(sdo, n, static_cast<std::uint8_t>(i + 1));  // 0x1018:01..04
  const PdoMapping& written = setup.mapping;
  r.mapping.rpdo_count = written.rpdo_count;
  r.mapping.tpdo_count = written.tpdo_count;
  for (std::uint16_t k = 0; k < written.rpdo_count; ++k)
    read_pdo(sdo, n, static_cast<std::uint16_t>(cia301::kRpdoCommunication + k),
             static_cast<std::uint16_t>(cia301::kRpdoMapping + k), written.rpdos[k], r.mapping.rpdos[k], r.differences);
  for (std::uint16_t k = 0; k < written.tpdo_count; ++k)
    read_pdo(sdo, n, static_cast<std::uint16_t>(cia301::kTpdoCommunication + k),
             static_cast<std::uint16_t>(cia301::kTpdoMapping + k), written.tpdos[k], r.mapping.tpdos[k], r.differences);
  return r;
}

std::string describe_identity(const DriveReadBack& read_back) {
  std::string text;
  for (const IdentityEntry& e : read_back.identity)
    text += (text.empty() ? "" : ", ") + std::string(e.name) + " " + (e.value ? hex(*e.value, 8) : e.note);
  return text;
}

}  // namespace jointd::can
