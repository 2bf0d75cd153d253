#pragma once
// `arm:` of a jointd config or a jointsim scenario: the arm's rigid-body model from a URDF
// (model/urdf_arm.hpp), and how the config's joints relate to it. Start-up only; throws ConfigError.
//
//   arm: {urdf: FILE, base_link: NAME, tip_link: NAME, gravity_m_s2: [x, y, z] (default [0, 0, −9.81]),
//         plant_urdf: FILE (default: urdf), controller_model: urdf | pendulums (default urdf)}
//
// FILE is relative to the config file's folder. plant_urdf is the simulated arm (jointsim, and
// jointd's in-process plant) when it is not the controller's model: a modelling error, as a
// joint's `plant:` is for a pendulum. The config's joints are the URDF's driven joints between
// base_link and tip_link, by name and in chain order; with `arm:` a joint has no `model`,
// `model_file` or `plant` (the URDF is both), and its `limits:` default to the URDF's <limit>.
// controller_model pendulums (jointsim only) gives the controller each joint's own pendulum
// (arm_stand_ins) instead of the arm: what jointd could do without a rigid-body model.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/arm_trajectory_config.hpp"
#include "config/yaml_reader.hpp"
#include "control/joint_limits.hpp"
#include "control/torque_feasibility.hpp"
#include "model/pendulum.hpp"
#include "model/urdf_arm.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

struct ArmConfig {
  std::string urdf_path;        ///< resolved against the config file's folder
  std::string plant_urdf_path;  ///< the simulated arm's (urdf_path when not given)
  std::string base_link;
  std::string tip_link;
  GravityVector gravity_m_s2{};
  std::shared_ptr<const UrdfArm> model;  ///< the controller's: the tables' feedforward, hold and stops
  std::shared_ptr<const UrdfArm> plant;  ///< the simulated arm (model itself when plant_urdf is not given)
  bool pendulum_controller = false;      ///< controller_model: pendulums
};

/// `arm:` of `map`, or nullopt when there is none. A URDF that cannot be used is a ConfigError at
/// arm.urdf (or arm.plant_urdf) with UrdfArm's message; a plant_urdf whose driven joints differ
/// from urdf's (names, order) is one too.
std::optional<ArmConfig> read_arm(YamlMap& map);

/// Joint `index` of the config, named `name`, against the URDF's driven joints in chain order:
/// a ConfigError at the joint's `name` (in `joints`) when it is not the URDF's joint `index`
/// (not in the chain, later in it, or a joint too many), naming both sides.
void check_arm_joint(const YamlMap& joint, std::size_t index, const std::string& name, const ArmConfig& arm);
/// After the last joint: a ConfigError at `key` of `map` when the URDF has driven joints the config lacks.
void check_arm_joint_count(const YamlMap& map, std::string_view key, std::size_t joints, const ArmConfig& arm);

/// The URDF's limits of a driven joint as the defaults of `limits:` and bounds on it: every limit
/// the config leaves out is the URDF's (position lower/upper, velocity, effort as max_torque_nm);
/// one the config sets beyond the URDF's is a ConfigError at that key of the joint's `limits`.
JointLimits merge_urdf_limits(const YamlMap& joint, const UrdfJoint& urdf, JointLimits limits);

/// Each joint's own pendulum in the arm (what a model per joint can know of it): I = M_jj(0), the
/// arm's inertia about the joint with every joint at 0 (the inverse dynamics of a unit acceleration
/// of that joint alone); b its URDF damping; mgl_e = |g_j| with that joint at π/2 and the others at
/// 0. For the pendulum URDF it is the pendulum. Used for what is still per joint (the controlled
/// stop's allowed deceleration, the compensating controller's state predictor) and for
/// arm.controller_model: pendulums.
std::vector<PendulumParams> arm_stand_ins(ArmDynamics& arm, const std::vector<UrdfJoint>& joints);

/// The feedforward of the arm's tables (trajectory/arm_tables.hpp) against each joint's torque
/// limit less its feedback_reserve_nm: a ConfigError at the first offending joint's
/// limits.max_torque_nm (in `joints`, the config's list) naming the torque needed and allowed. With
/// `arm:`, a trajectory's torque_limit_policy time_scale is a ConfigError at it (the arm's moves
/// are not scaled joint by joint). Returns each joint's verdict (needed and allowed torque).
std::vector<TorqueFeasibility> check_arm_torque(const YamlList& joints, const std::vector<TrajectorySpec>& specs,
                                                const std::vector<JointLimits>& limits, ArmDynamics& arm,
                                                double control_period_s, HoldCompensation compensation);

/// What the readers do after the last joint of a config with `arm:` (`map` holds its list
/// `joints`): check_arm_joint_count, check_arm_torque, and each joint's stand-in pendulum of the
/// model and of the plant (arm_stand_ins).
struct ArmStandIns {
  std::vector<PendulumParams> model;
  std::vector<PendulumParams> plant;
  std::vector<TorqueFeasibility> feasibility;  ///< check_arm_torque's
};
ArmStandIns finish_arm_joints(const YamlMap& map, const ArmConfig& arm, const std::vector<TrajectorySpec>& specs,
                              const std::vector<JointLimits>& limits, double control_period_s,
                              HoldCompensation compensation);

/// Why `adaptation:` and `identification` do not go with `arm:`, for their messages.
extern const char* const kArmAdaptationRefused;

/// The readers' arm-wide step after the last joint of `map` (a jointd config or a jointsim
/// scenario, holding `joints`), the same for both: with arm_moves or waypoints, every joint's
/// trajectory and torque verdict from them (read_arm_trajectory, the path checked through `arm`'s
/// model or, without `arm:`, through the joints' pendulums; `names` name the joints in its
/// messages); then with `arm:`, finish_arm_joints (each joint's stand-in pendulums of the model
/// and of the plant, the arm's torque verdicts), and `adaptation:` refused. `Joint` is a
/// DaemonJoint or a SimJoint: its model, plant, trajectory, limits and feasibility.
template <class Joint>
void read_arm_joints(YamlMap& map, const ArmConfig* arm, const std::vector<std::string>& names,
                     std::vector<Joint>& joints, double control_period_s, HoldCompensation compensation) {
  if (has_arm_trajectory(map)) {
    std::vector<ArmPathJoint> path_joints;
    std::vector<PendulumParams> models;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      path_joints.push_back({names[j], joints[j].limits});
      models.push_back(joints[j].model);
    }
    const std::vector<TorqueFeasibility> verdicts =
        read_arm_trajectory(map, path_joints, models, arm ? arm->model.get() : nullptr, control_period_s, compensation);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      joints[j].feasibility = verdicts[j];
      joints[j].trajectory = verdicts[j].spec;
    }
  }
  if (!arm) return;
  std::vector<TrajectorySpec> specs;
  std::vector<JointLimits> limits;
  for (const Joint& j : joints) {
    specs.push_back(j.trajectory);
    limits.push_back(j.limits);
  }
  const ArmStandIns stand_ins = finish_arm_joints(map, *arm, specs, limits, control_period_s, compensation);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    joints[j].model = stand_ins.model[j];
    joints[j].plant = stand_ins.plant[j];
    joints[j].feasibility = stand_ins.feasibility[j];
  }
  if (map.has("adaptation")) map.fail("adaptation", kArmAdaptationRefused);
}

}  // namespace jointd
