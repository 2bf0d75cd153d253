#pragma once
// Reading the per-joint pieces shared by every config file: a pendulum parameter set, PD gains,
// a trajectory of moves. Start-up only; throws ConfigError.

#include "config/yaml_reader.hpp"
#include "control/controller.hpp"
#include "control/joint_limits.hpp"
#include "control/torque_feasibility.hpp"
#include "model/pendulum.hpp"
#include "sim/simulator.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// Positions are angles of one joint: several turns either way is already far outside any arm.
/// Every target, initial position and soft limit is within ±this.
inline constexpr double kMaxAngleRad = 100.0;

/// {inertia_kgm2 > 0, damping_nms ≥ 0, gravity_torque_nm ≥ 0}
PendulumParams read_pendulum(YamlMap map);
/// A joint's controller model: its `model` map, or `model_file: PATH`, a file as `jointsim identify
/// --out` writes (`joints: [{model: {...}}, ...]`), of which entry `index` is taken. A relative PATH
/// is relative to the folder of the file that names it.
PendulumParams read_model(YamlMap& joint, std::size_t index);
/// {kp_nm_per_rad ≥ 0, kd_nms_per_rad ≥ 0}
PdGains read_gains(YamlMap map);
/// {max_torque_nm, max_torque_rate_nm_s, min_position_rad, max_position_rad, max_velocity_rad_s,
///  max_following_error_rad}, each optional (absent: off), all > 0 but the position limits.
JointLimits read_limits(YamlMap map);
/// {initial_position_rad, filter_cutoff_hz, torque_limit_policy, feedback_reserve_nm,
///  moves: [{target_rad, duration_s, start_delay_s, dwell_s}]}
/// control_period_s is needed to reject a trajectory shorter than one tick.
TrajectorySpec read_trajectory(YamlMap map, double control_period_s);
/// Checks a joint's trajectory against its torque limit (control/torque_feasibility.hpp) and
/// returns the verdict, whose spec is the trajectory to run. `joint` is the joint's map, which
/// holds `limits` and `trajectory`: a refusal is a ConfigError at limits.max_torque_nm naming the
/// torque needed and allowed.
TorqueFeasibility check_joint_torque(const YamlMap& joint, const TrajectorySpec& trajectory,
                                     const PendulumParams& model, const JointLimits& limits, double control_period_s,
                                     HoldCompensation compensation);

/// Checks a joint's whole table (as the loop will run it: `trajectory`, after any time-scaling)
/// against its soft limits: every θ_d within [min_position_rad, max_position_rad] and every |θ̇_d|
/// within max_velocity_rad_s, so that a config that passes cannot fault on its own plan mid-move.
/// `joint` is the joint's map: a violation is a ConfigError at the offending move's target_rad
/// (position) or duration_s (velocity), or at trajectory.initial_position_rad, naming the limit.
void check_joint_state_limits(const YamlMap& joint, const TrajectorySpec& trajectory, const PendulumParams& model,
                              const JointLimits& limits, double control_period_s);

/// Rejects a run of more than kMaxRunSamples ticks × joints, at `key` of `map` (the joints list).
void check_run_size(const SimRun& run, const YamlMap& map, std::string_view key);

/// {target_rad in [-100, 100], duration_s ≥ control_period_s, start_delay_s (default duration_s/2), dwell_s}
MoveSpec read_move(YamlMap map, double control_period_s);
/// One of feedback, feedforward, combined.
ControllerMode read_controller_mode(YamlMap& map, std::string_view key);
std::vector<std::string> controller_mode_names();

}  // namespace jointd
