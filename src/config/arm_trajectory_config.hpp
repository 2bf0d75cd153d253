#pragma once
// `arm_moves:` and `waypoints:`, a trajectory of the whole arm instead of each joint's
// `trajectory:` (docs/config.md), in a oneshot jointd config and a jointsim scenario:
//   arm_moves: [{to_rad: [one per joint], duration_s, start_delay_s, dwell_s}]
//               every joint's sine-pulse move from 0 rad with one timing (trajectory/arm_trajectory.hpp)
//   waypoints: [{t_s, positions_rad: [one per joint], velocities_rad_s: [one per joint]}]
//               the C² quintic path through them (trajectory/waypoint_path.hpp)
// Both are checked against every joint's position, velocity and torque limit over the sampled
// path, the torque through the arm's model (control/arm_path_check.hpp). Start-up only; throws
// ConfigError.

#include <vector>

#include "config/yaml_reader.hpp"
#include "control/arm_path_check.hpp"
#include "control/torque_feasibility.hpp"
#include "model/arm_dynamics.hpp"
#include "model/pendulum.hpp"

namespace jointd {

/// Whether `map` has arm_moves or waypoints (then its joints have no `trajectory`).
bool has_arm_trajectory(const YamlMap& map);

/// Reads the one of arm_moves and waypoints that `map` has (both: an error): one verdict per
/// joint of `joints`, whose spec is the joint's trajectory (never time-scaled: a path that does
/// not fit is refused). `models` are the joints' controller models (the verdicts' feedforward);
/// the path's torque is checked through `arm` (the config's `arm:`), or, null, through `models`.
std::vector<TorqueFeasibility> read_arm_trajectory(YamlMap& map, const std::vector<ArmPathJoint>& joints,
                                                   const std::vector<PendulumParams>& models, const ArmDynamics* arm,
                                                   double control_period_s, HoldCompensation compensation);

/// `waypoints`: [{t_s, positions_rad, velocities_rad_s}], `joints` values each, range-checked
/// (their form as a path is check_waypoint_form's).
std::vector<Waypoint> read_waypoints(YamlList list, std::size_t joints);

}  // namespace jointd
