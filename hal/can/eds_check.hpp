#pragma once
// A drive's configuration checked against its EDS (hal/can/eds.hpp), for --check-config and every
// start (docs/drives.md, "Checking the config against the EDS"):
//   - every object the mapping maps exists, is PDO-mappable, has the entry's width, and the
//     access of its direction: an RPDO's the master writes (rw, rww, rwr, wo), a TPDO's the drive
//     sends (ro, const, rw, rwr, rww); an RPDO's dummy entry 0x0002..0x0007 needs no object;
//   - the PDOs fit: NrOfRXPDO / NrOfTXPDO, and each PDO used has its communication and mapping
//     objects with sub-indices enough for its entries, writable (jointd writes them);
//   - the objects commissioning needs exist (0x1000, 0x6040, 0x6041, 0x6060, 0x6061, 0x6076);
//   - the optional objects jointd writes (0x60C2 subs 1 and 2, 0x6502, 0x60A9, 0x1016:01, 0x6007,
//     0x1017, 0x1019, 0x6072, 0x605A, 0x1015, 0x1006) are present and writable, or noted: the
//     drive keeps its own value there.
// Errors name the EDS file, the section and the object ("vendor.eds: TPDO1 entry 1 [1A00sub1]
// maps 0x6041:00: [6041] 'Statusword' is not PDO-mappable (PDOMapping=0)"). Start-up only.

#include <string>
#include <vector>

#include "hal/can/drive_setup.hpp"
#include "hal/can/eds.hpp"
#include "hal/can/pdo_map.hpp"

namespace jointd::can {

/// What jointd writes besides the drive's own block (the bus's and the can.* settings).
struct EdsWrites {
  bool sync_counter = false;       ///< 0x1019 (can.buses[].sync_counter_overflow)
  bool heartbeat_consumer = true;  ///< 0x1016:01 and 0x6007 (can.drive_consumer_time_ms > 0)
  bool heartbeat_producer = true;  ///< 0x1017 (can.heartbeat_producer_ms > 0)
};

struct EdsReview {
  std::vector<std::string> errors;  ///< the config cannot run on this drive
  std::vector<std::string> notes;   ///< optional objects absent or read-only: the drive keeps its value
};

EdsReview check_against_eds(const Eds& eds, const DriveSetup& setup, const EdsWrites& writes);

/// The EDS's default mapping (its DefaultValues of 0x1400..0x1403 / 0x1600..0x1603 and
/// 0x1800..0x1803 / 0x1A00..0x1A03, for `node`), one PDO per line: "TPDO1 0x181 type 255:
/// 0x6041:00/16 0x6064:00/32"; a PDO whose default COB-ID has bit 31 set (not valid) is left out.
std::vector<std::string> describe_eds_default_mapping(const Eds& eds, NodeId node);
/// The same lines for the mapping jointd writes.
std::vector<std::string> describe_mapping(const PdoMapping& mapping);

}  // namespace jointd::can
