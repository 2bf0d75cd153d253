#pragma once
// What a commissioned drive holds, read back by SDO (jointd --commission, docs/drives.md "The
// commissioning run"): its identity 0x1018 and, for every PDO the mapping uses, what
// commissioning wrote (hal/can/drive_commissioning.hpp) — 0x1400+k / 0x1800+k sub 1 COB-ID and
// sub 2 transmission type, 0x1600+k / 0x1A00+k sub 0 count and the entries — compared with the
// mapping written. A drive that acknowledged a write but holds another value (a firmware that
// keeps its own mapping, a fixed entry) is named object by object.
//
// Start-up only, not real-time. A read of a PDO object that fails throws CanError naming the
// node and the object (they are mandatory: commissioning just wrote them); the identity's subs
// are optional, each noted when absent or unreadable.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hal/can/drive_setup.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo_client.hpp"

namespace jointd::can {

/// One sub of 0x1018 as the drive has it.
struct IdentityEntry {
  std::uint8_t sub_index = 0;
  const char* name = "";               ///< "vendor-ID", "product code", "revision number", "serial number"
  std::optional<std::uint32_t> value;  ///< nullopt: absent or not read (`note` says which)
  std::string note;                    ///< "absent", "not read (abort 0x08000000)", "not read (no valid answer)"
};

struct DriveReadBack {
  std::array<IdentityEntry, 4> identity;  ///< 0x1018:01 .. :04
  /// The PDOs the setup's mapping uses, as the drive holds them: COB-ID (its low 11 bits),
  /// transmission type, entries (at most kMaxMappedObjects read).
  PdoMapping mapping;
  /// Each object whose value differs from the one written, e.g. "0x1A00:02 reads 0x60770010
  /// (0x6077:00/16), written 0x60640020 (0x6064:00/32)"; empty when the drive holds the mapping.
  std::vector<std::string> differences;
};

/// Reads back `setup`'s identity and mapping on a commissioned drive (pre-operational or
/// operational: SDO).
DriveReadBack read_back(SdoClient& sdo, const DriveSetup& setup);

/// "vendor-ID 0x0000029C, product code 0x00001234, revision number absent, serial number absent".
std::string describe_identity(const DriveReadBack& read_back);

}  // namespace jointd::can
