#pragma once
// Does a planned path of the whole arm stay within every joint's limits? The one check of arm
// moves and waypoints, for the config's and the control socket's alike. Each joint's table is
// sampled at the control period; at every tick, for every joint:
//   position  θ_d within [min_position_rad, max_position_rad] (1e-9 rad of slack: a target on a limit),
//   velocity  |θ̇_d| ≤ max_velocity_rad_s,
//   torque    |τ_j| ≤ max_torque_nm, τ = ArmDynamics::inverse_dynamics(θ_d, θ̇_d, θ̈_d): the
//             torque the arm's model needs to follow the path (without the feedback's share).
// Start-up or the service handler's thread: allocates; `arm` is used, so pass a clone per thread.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "control/joint_limits.hpp"
#include "model/arm_dynamics.hpp"
#include "trajectory/trajectory_table.hpp"
#include "trajectory/waypoint_path.hpp"

namespace jointd {

struct ArmPathJoint {
  std::string name;
  JointLimits limits;
};

/// The first limit broken, at which tick.
struct PathViolation {
  std::size_t tick = 0;
  std::string message;  ///< "joint elbow: θ_d reaches 2.1 rad at t = 1.2 s, above limits.max_position_rad 2"
};

/// Checks `specs` (one per joint of `joints`, in the order of arm's joints) at period_s.
std::optional<PathViolation> check_arm_path(const std::vector<TrajectorySpec>& specs,
                                            const std::vector<ArmPathJoint>& joints, ArmDynamics& arm, double period_s);

/// The whole check of waypoints: their form (check_waypoint_form), then the path's limits
/// (check_arm_path). A limit is named with the waypoint whose segment breaks it.
std::optional<WaypointError> check_waypoints(const std::vector<Waypoint>& waypoints,
                                             const std::vector<ArmPathJoint>& joints, ArmDynamics& arm,
                                             double period_s);

}  // namespace jointd
