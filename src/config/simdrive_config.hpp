#pragma once
// jointd-simdrive's configuration (config/simdrive.yaml documents every key) and the command
// line's --inject faults. Start-up only: throws ConfigError with file:line:column, key, value and
// what is allowed; unknown and duplicate keys are rejected.

#include <string>
#include <vector>

#include "hal/simdrive/fault_plan.hpp"
#include "hal/simdrive/sim_drive.hpp"

namespace jointd::simdrive {

struct SimDriveConfig {
  DriveTiming timing;
  std::vector<DriveSettings> nodes;  ///< at least one, distinct node-IDs
  std::vector<FaultPlan> faults;     ///< parallel to nodes
};

SimDriveConfig load_simdrive_config(const std::string& path);

/// Adds one fault given as a YAML flow mapping with the keys of a `faults` entry, e.g.
/// "{kind: drive_fault, at_s: 2.5, error_code: 0x4310}".
void add_injected_fault(SimDriveConfig& config, const std::string& yaml_mapping);

}  // namespace jointd::simdrive
