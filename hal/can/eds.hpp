#pragma once
// A drive's electronic data sheet (CiA 306 EDS, the vendor's INI file): which objects the drive
// has, with their data type, access and PDO mappability, the PDO counts it supports and the
// default values (its factory mapping). Read with libinih (Debian libinih-dev); checked against a
// drive's configuration by hal/can/eds_check.hpp. Start-up only, not real-time.
//
// Sections: [1000] is object 0x1000 (a VAR: its keys are the object's); [1018] with
// SubNumber and [1018sub0] .. [1018sub4] are a RECORD's or ARRAY's entries. [DeviceInfo]'s
// NrOfRXPDO / NrOfTXPDO are the PDO counts. Other sections are read over.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can/cob_id.hpp"

namespace jointd::can {

/// An EDS that cannot be read (no such file, a line inih cannot parse, a value out of place).
class EdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// AccessType as CiA 306 spells it.
enum class EdsAccess : std::uint8_t { ro, wo, rw, rwr, rww, const_value };

/// One entry: a VAR object at sub 0, or a sub-index of a RECORD / ARRAY.
struct EdsEntry {
  std::uint16_t index = 0;
  std::uint8_t sub_index = 0;
  std::string section;          ///< as the file spells it: "6041", "1A00sub1"
  std::string name;             ///< ParameterName
  std::uint16_t data_type = 0;  ///< DataType: 0x0002 INTEGER8 .. 0x0007 UNSIGNED32, 0x0009 VISIBLE_STRING, ...
  EdsAccess access = EdsAccess::ro;
  bool pdo_mapping = false;   ///< PDOMapping=1
  std::string default_value;  ///< DefaultValue as written ("0x60410010", "$NODEID+0x180"); empty when none
};

struct Eds {
  std::string file;  ///< for messages
  std::vector<EdsEntry> entries;
  std::uint8_t rx_pdos = 0;  ///< [DeviceInfo] NrOfRXPDO
  std::uint8_t tx_pdos = 0;  ///< [DeviceInfo] NrOfTXPDO

  const EdsEntry* find(std::uint16_t index, std::uint8_t sub_index) const noexcept;
  /// Some entry of the object exists (any sub-index).
  bool has(std::uint16_t index) const noexcept;
};

/// The EDS in `text`; `file` names it in messages. Throws EdsError naming the file, the line or
/// section and what was expected.
Eds parse_eds(std::string_view text, std::string file);
/// The EDS in the file at `path`.
Eds load_eds(const std::string& path);

/// The size in bits of a CiA 301 basic data type (BOOLEAN 1 .. UNSIGNED64 64); 0 for the others
/// (strings, domains).
unsigned data_type_bits(std::uint16_t data_type) noexcept;
std::string_view to_string(EdsAccess access) noexcept;
/// The access lets the master write it (an RPDO's object): rw, rww, rwr, wo.
bool writable(EdsAccess access) noexcept;
/// The drive can send it (a TPDO's object): ro, const, rw, rwr, rww.
bool readable(EdsAccess access) noexcept;

/// A DefaultValue as a number for node `node`: decimal, 0x hex, 0 octal, with "$NODEID+" (or
/// "+$NODEID") added; nullopt when it is none of these (an empty value, a string).
std::optional<std::uint32_t> default_number(std::string_view value, NodeId node) noexcept;

}  // namespace jointd::can
