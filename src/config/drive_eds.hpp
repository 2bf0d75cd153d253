#pragma once
// `drive.eds: FILE` (docs/drives.md, "Checking the config against the EDS"): the drive's EDS
// read (hal/can/eds.hpp) and its configured mapping and objects checked against it
// (hal/can/eds_check.hpp) at load, so that --check-config and every start refuse a config the
// drive cannot take. Start-up only.

#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "config/yaml_reader.hpp"

namespace jointd {

/// Checks `drive` (its eds_path set) against its EDS. Throws ConfigError at `drive_map`'s `eds`
/// key, with every problem found, when the EDS cannot be read or the config does not fit it;
/// appends to `notes` the optional objects it lacks and the EDS's default mapping beside jointd's.
void check_drive_eds(const YamlMap& drive_map, const DriveSettings& drive, const CanBackendSettings& can,
                     const std::string& joint_name, std::vector<std::string>& notes);

}  // namespace jointd
