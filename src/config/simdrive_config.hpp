#pragma once
// jointd-simdrive's configuration (config/simdrive.yaml documents every key) and the command
// line's --inject faults. Start-up only: throws ConfigError with file:line:column, key, value and
// what is allowed; unknown and duplicate keys are rejected.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/simdrive/fault_plan.hpp"
#include "hal/simdrive/sim_drive.hpp"
#include "model/arm_dynamics.hpp"

namespace jointd::simdrive {

/// `arm:`: one coupled arm as the load of every node (hal/simdrive/arm_plant.hpp), each node
/// driving the URDF joint its `joint:` names (DriveSettings::arm_joint).
struct SimArmConfig {
  std::unique_ptr<ArmDynamics> model;    ///< the arm of arm.urdf from arm.base_link to arm.tip_link
  std::vector<std::string> joint_names;  ///< its driven joints in chain order
  std::vector<double> initial_rad;       ///< per joint in chain order: its node's initial_position_rad
};

struct SimDriveConfig {
  DriveTiming timing;
  std::vector<DriveSettings> nodes;     ///< at least one, distinct node-IDs per interface
  std::vector<std::string> interfaces;  ///< parallel to nodes: the node's `interface` ("" = the command line's)
  std::vector<FaultPlan> faults;        ///< parallel to nodes
  std::optional<SimArmConfig> arm;      ///< lockstep mode only; every URDF joint has exactly one node
};

SimDriveConfig load_simdrive_config(const std::string& path);

/// Adds one fault given as a YAML flow mapping with the keys of a `faults` entry, e.g.
/// "{kind: drive_fault, at_s: 2.5, error_code: 0x4310}".
void add_injected_fault(SimDriveConfig& config, const std::string& yaml_mapping);

}  // namespace jointd::simdrive
