#pragma once
// Reading the per-joint pieces shared by every config file: a pendulum parameter set, PD gains,
// a trajectory of moves. Start-up only; throws ConfigError.

#include "config/yaml_reader.hpp"
#include "control/controller.hpp"
#include "control/joint_limits.hpp"
#include "control/torque_feasibility.hpp"
#include "model/command_delay.hpp"
#include "model/pendulum.hpp"
#include "model/urdf_arm.hpp"
#include "trajectory/trajectory_bounds.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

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

/// Checks where a joint's trajectory goes, before its torque is: trajectory.initial_position_rad
/// and every move's target_rad within [min_position_rad, max_position_rad]. `joint` is the joint's
/// map: a violation is a ConfigError at that key naming the limit (and degrees_hint's text).
void check_joint_positions(const YamlMap& joint, const TrajectorySpec& trajectory, const JointLimits& limits);
/// " (moves[i].target_rad 45 is more than 2π: degrees by mistake? 45° is 0.785398 rad)" for the
/// first target beyond ±2π, for the messages a target in degrees leads to; "" when there is none.
std::string degrees_hint(const TrajectorySpec& trajectory);

/// Checks a joint's whole table (as the loop will run it: `trajectory`, after any time-scaling)
/// against its soft limits: every θ_d within [min_position_rad, max_position_rad] and every |θ̇_d|
/// within max_velocity_rad_s, so that a config that passes cannot fault on its own plan mid-move.
/// `joint` is the joint's map: a violation is a ConfigError at the offending move's target_rad
/// (position: the path between ends check_joint_positions passed) or duration_s (velocity),
/// naming the limit.
void check_joint_state_limits(const YamlMap& joint, const TrajectorySpec& trajectory, const PendulumParams& model,
                              const JointLimits& limits, double control_period_s);

/// Rejects a run of more than kMaxRunSamples ticks × joints, at `key` of `map` (the joints list).
void check_run_size(std::size_t ticks, std::size_t joints, double control_period_s, const YamlMap& map,
                    std::string_view key);

/// The keys a joint has in every config file, read and checked.
struct CommonJoint {
  PendulumParams plant;  ///< CommonJointOptions::has_plant only: the simulated arm
  PendulumParams model;  ///< `model`, or `model_file`
  PdGains gains;
  TrajectorySpec trajectory;      ///< the one to run: feasibility.spec (time-scaled when it says so)
  JointLimits limits;             ///< `limits`, optional (absent: off)
  TorqueFeasibility feasibility;  ///< the trajectory against limits.max_torque_nm
};

/// What a config's joints have besides the common keys.
struct CommonJointOptions {
  double control_period_s = 0.001;
  HoldCompensation compensation;    ///< the tables' (for the torque check)
  bool has_trajectory = true;       ///< false: no `trajectory` key is read; it holds at 0 (jointd's mode service)
  bool check_state_limits = false;  ///< the whole table against the soft limits (check_joint_state_limits)
  bool needs_max_torque = false;    ///< limits.max_torque_nm is required (a real drive)
  bool has_plant = false;           ///< a `plant` map is read (the arm is simulated)
  /// With `arm:`, the URDF's driven joint this one is (config/arm_config.hpp): no model, model_file
  /// or plant is read (model and plant are left at their defaults, for the caller to set), limits
  /// default to and are bounded by the URDF's, and the torque check is the whole arm's, done by the caller.
  const UrdfJoint* arm_joint = nullptr;
};

/// Joint `index`'s common keys from its map `joint` (the caller reads the rest and finishes it):
/// model, gains, trajectory, limits, the torque and (optionally) state-limit checks, the plant.
CommonJoint read_common_joint(YamlMap& joint, std::size_t index, const CommonJointOptions& options);

/// `compensation:` of `map` (a scenario, or jointd's top level): absent: off; present: on, with
/// delay_ticks in [0, kMaxDelayTicks], `default_delay_ticks` (the plant's delay) when not given.
HoldCompensation read_compensation(YamlMap& map, int default_delay_ticks);

/// {target_rad within ±kMaxAngleRad, duration_s in [control_period_s, kMaxDurationS],
///  start_delay_s (default duration_s/2), dwell_s in [0, kMaxDurationS]}
MoveSpec read_move(YamlMap map, double control_period_s);
/// One of feedback, feedforward, combined.
ControllerMode read_controller_mode(YamlMap& map, std::string_view key);
std::vector<std::string> controller_mode_names();

}  // namespace jointd
