#include "trajectory/arm_trajectory.hpp"

namespace jointd {

std::vector<TrajectorySpec> arm_move_trajectories(const std::vector<ArmMove>& moves,
                                                  const std::vector<double>& initial_rad, double filter_cutoff_hz) {
  std::vector<TrajectorySpec> specs(initial_rad.size());
  for (std::size_t j = 0; j < specs.size(); ++j) {
    specs[j].initial_position_rad = initial_rad[j];
    specs[j].filter_cutoff_hz = filter_cutoff_hz;
    for (const ArmMove& m : moves) specs[j].moves.push_back({m.to_rad[j], m.duration_s, m.start_delay_s, m.dwell_s});
  }
  return specs;
}

std::vector<TrajectorySpec> waypoint_trajectories(const std::vector<Waypoint>& waypoints, std::size_t joints) {
  std::vector<TrajectorySpec> specs(joints);
  for (std::size_t j = 0; j < joints; ++j) {
    specs[j].knots = joint_knots(waypoints, j);
    specs[j].initial_position_rad = specs[j].knots.front().motion.position_rad;
  }
  return specs;
}

}  // namespace jointd
