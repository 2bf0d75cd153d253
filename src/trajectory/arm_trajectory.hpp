#pragma once
// Trajectories of the whole arm, as one TrajectorySpec per joint (trajectory_table.hpp), so that
// every table, plant and check of a joint's trajectory runs them unchanged:
//   arm moves   every joint's sine-pulse move (paper II.B, smoothed by G_f) with one start delay,
//               duration and dwell: the joints start and arrive together;
//   waypoints   the quintic path through timed waypoints (waypoint_path.hpp).
// Start-up only (allocates).

#include <cstddef>
#include <vector>

#include "trajectory/trajectory_table.hpp"
#include "trajectory/waypoint_path.hpp"

namespace jointd {

/// One move of the whole arm: each joint j to to_rad[j], all in one duration_s after one
/// start_delay_s, then dwell_s.
struct ArmMove {
  std::vector<double> to_rad;
  double duration_s = 1.0;
  double start_delay_s = 0.5;
  double dwell_s = 0.0;
};

/// Joint j's trajectory of `moves` from initial_rad[j] (one per joint; filter ω_f 2π·cutoff_hz).
std::vector<TrajectorySpec> arm_move_trajectories(const std::vector<ArmMove>& moves,
                                                  const std::vector<double>& initial_rad, double filter_cutoff_hz);

/// Joint j's trajectory through `waypoints` (their form checked: check_waypoint_form), for
/// `joints` joints.
std::vector<TrajectorySpec> waypoint_trajectories(const std::vector<Waypoint>& waypoints, std::size_t joints);

}  // namespace jointd
