#pragma once
// The per-tick tables of all joints with the feedforward of the whole arm (model/arm_dynamics.hpp):
//
//   u_ff(t_k) = τ_ID(q_d(t_k), q̇_d(t_k), q̈_d(t_k))   (RNE of the chain, friction included)
//
// one inverse-dynamics call per tick for all joints, at start-up, off the real-time thread.
// Every joint's table has the same length (the longest joint's): a joint that has arrived holds
// its target while another still moves, and its feedforward follows the others' motion. The last
// sample holds the whole arm at rest at its targets with g(q) as the feedforward.
//
// With HoldCompensation (the torque of tick k acts, held constant, over [t_{k+d}, t_{k+d+1})) the
// reference is q_d(t_{k+d}) and the feedforward the mean of τ_ID over that interval by Simpson's
// rule on the desired motion at its ends and midpoint: (τ(t_a) + 4·τ(t_m) + τ(t_b))/6. The
// pendulum's exact mean (trajectory_table.hpp) has no closed form for a chain. Against that exact
// mean on the pendulum at 1 ms: up to 1.3e-6 N·m in the 75 ms after a sine pulse begins or ends
// (the desired motion's third derivative has a kink there, and the 30 Hz filter's transient
// follows it), below 1e-9 N·m elsewhere (tests/unit/trajectory/arm_tables_test.cpp).
//
// For PendulumArm (every joint its own pendulum, what a config without `arm:` has), the tables
// are TrajectoryTable's per joint, exactly as without an arm model.
//
// Start-up only: allocates.

#include <cstddef>
#include <vector>

#include "model/arm_dynamics.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// One joint's desired motion sampled every half control period, t_i = i·period_s/2, i = 0 … n−1;
/// the last entry is at rest at the joint's final target (read past the end: that entry).
struct HalfPeriodPath {
  std::vector<double> position_rad;
  std::vector<double> velocity_rad_s;
  std::vector<double> acceleration_rad_s2;
  double max_excursion_rad = 0.0;  ///< θ_max of the percent error (TrajectoryTable::max_excursion_rad)
};

/// Joint j's sine-pulse trajectory sampled as a HalfPeriodPath over trajectory_ticks(spec, period_s).
HalfPeriodPath half_period_path(const TrajectorySpec& spec, double period_s);

/// The samples → table step with the arm's feedforward: one table per path (in chain order, one
/// per joint of `arm`), all of the longest path's ticks, each sample's feedforward from
/// arm.inverse_dynamics() of all joints (see above). Preconditions: paths.size() == arm.dof(),
/// every path not empty.
std::vector<TrajectoryTable> arm_feedforward_tables(const std::vector<HalfPeriodPath>& paths, ArmDynamics& arm,
                                                    double period_s, HoldCompensation compensation);

/// Tables of the sine-pulse trajectories `specs` (one per joint, chain order) with the feedforward
/// of `arm`: for a PendulumArm TrajectoryTable(spec, joint's pendulum, …) per joint, else
/// arm_feedforward_tables of their half_period_path()s.
std::vector<TrajectoryTable> build_arm_tables(const std::vector<TrajectorySpec>& specs, ArmDynamics& arm,
                                              double period_s, HoldCompensation compensation);

}  // namespace jointd
