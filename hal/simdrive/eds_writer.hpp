#pragma once
// The EDS (CiA 306) of a simulated drive: its object dictionary (object_dictionary.hpp: which
// objects exist, their size, access and mappability) with the profile's defaults (identity, the
// stored PDOs as its factory mapping, 0x60A9 when it has one, 0x6076 writable and 0 when the master
// must write it, else the node's rated torque), as a vendor ships one. `jointd-simdrive --write-eds FILE` writes it, so
// that a jointd config is checked against the drive it runs with (docs/drives.md). Start-up only.

#include <cstdint>
#include <string>

#include "hal/simdrive/drive_profile.hpp"

namespace jointd::simdrive {

/// What a node's settings give its EDS beyond the profile (config/simdrive.yaml's keys).
struct EdsNodeValues {
  std::uint32_t rated_torque_mnm = 10000;  ///< 0x6076's DefaultValue (mN·m) where the master need not write it
  std::uint16_t heartbeat_ms = 100;        ///< 0x1017's DefaultValue (ms)
};

/// The EDS text: every entry with ParameterName, ObjectType, DataType, AccessType, DefaultValue
/// (its value after a reset node) and PDOMapping (CiA 306); node-dependent values with $NODEID.
std::string write_eds(const DriveProfile& profile, const EdsNodeValues& node);

}  // namespace jointd::simdrive
