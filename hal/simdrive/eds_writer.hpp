#pragma once
// The EDS (CiA 306) of a simulated drive: its object dictionary (object_dictionary.hpp: which
// objects exist, their size, access and mappability) with the profile's defaults (identity, the
// stored PDOs as its factory mapping, 0x60A9 when it has one, 0x6076 writable when the master must
// write it), as a vendor ships one. `jointd-simdrive --write-eds FILE` writes it, so that a
// jointd config is checked against the drive it runs with (docs/drives.md). Start-up only.

#include <string>

#include "hal/simdrive/drive_profile.hpp"

namespace jointd::simdrive {

/// The EDS text; node-dependent values are written with $NODEID.
std::string write_eds(const DriveProfile& profile);

}  // namespace jointd::simdrive
