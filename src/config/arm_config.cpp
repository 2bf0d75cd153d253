#include "config/arm_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <urdf_parser/urdf_parser.h>

#include "config/config_paths.hpp"
#include "model/pendulum_arm.hpp"
#include "trajectory/arm_tables.hpp"

namespace jointd {

const char* const kArmAdaptationRefused =
    "adaptation fits the pendulum's three parameters (I, b, mgl_e) per joint, and with arm: the model is the "
    "URDF's rigid-body dynamics, coupled across joints, which has no such parameters; allowed: no adaptation "
    "with arm: (learning: is per joint and model-free, and is allowed)";

namespace {

std::string chain_names(const ArmConfig& arm) {
  std::string names;
  for (const UrdfJoint& j : arm.model->joints()) names += (names.empty() ? "" : ", ") + j.name;
  return names.empty() ? "none" : names;
}

std::string chain(const ArmConfig& arm) {
  return "the chain " + arm.base_link + " → " + arm.tip_link + " of " + arm.urdf_path;
}

std::shared_ptr<const UrdfArm> load_arm(YamlMap& m, std::string_view key, const std::string& path,
                                        const ArmConfig& arm) {
  try {
    return std::make_shared<const UrdfArm>(
        UrdfArm::from_urdf_file(path, arm.base_link, arm.tip_link, arm.gravity_m_s2));
  } catch (const UrdfError& e) {
    m.fail(key, e.what());
  }
}

// Why the URDF's joint `name` is not one of the chain's driven joints (read again: start-up only).
std::string why_not_driven(const ArmConfig& arm, const std::string& name) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(arm.urdf_path);
  const urdf::JointConstSharedPtr joint = model ? model->getJoint(name) : nullptr;
  if (!joint) return "is not a joint of " + arm.urdf_path;
  const std::string between = " (between links " + joint->parent_link_name + " and " + joint->child_link_name + ")";
  if (joint->type == urdf::Joint::FIXED) return "is a fixed joint of " + arm.urdf_path + between + ": nothing to drive";
  return "is not on " + chain(arm) + between;
}

}  // namespace

std::optional<ArmConfig> read_arm(YamlMap& map) {
  if (!map.has("arm")) return std::nullopt;
  YamlMap m = map.map("arm");
  ArmConfig arm;
  arm.urdf_path = resolve_config_path(m.where().file(), m.string("urdf"));
  arm.base_link = m.string("base_link");
  arm.tip_link = m.string("tip_link");
  if (m.has("gravity_m_s2")) {
    YamlList g = m.list("gravity_m_s2");
    if (g.size() != 3)
      g.fail("expected [x, y, z] in m/s² (the base link's frame), got " + std::to_string(g.size()) + " numbers");
    arm.gravity_m_s2 = {g.number(0, {-100.0, 100.0}), g.number(1, {-100.0, 100.0}), g.number(2, {-100.0, 100.0})};
  }
  arm.model = load_arm(m, "urdf", arm.urdf_path, arm);
  if (arm.model->dof() == 0)
    m.fail("tip_link", chain(arm) + " has no driven joint; allowed: a chain with at least one");
  if (m.has("plant_urdf")) {
    arm.plant_urdf_path = resolve_config_path(m.where().file(), m.string("plant_urdf"));
    arm.plant = load_arm(m, "plant_urdf", arm.plant_urdf_path, arm);
    std::string plant_names;
    for (const UrdfJoint& j : arm.plant->joints()) plant_names += (plant_names.empty() ? "" : ", ") + j.name;
    if (plant_names != chain_names(arm))
      m.fail("plant_urdf", "its driven joints between " + arm.base_link + " and " + arm.tip_link + " are (" +
                               plant_names + "), the model's (" + arm.urdf_path + ") are (" + chain_names(arm) +
                               "); allowed: the same joints in the same order");
  } else {
    arm.plant_urdf_path = arm.urdf_path;
    arm.plant = arm.model;
  }
  arm.pendulum_controller = m.choice_or("controller_model", "urdf", {"urdf", "pendulums"}) == "pendulums";
  m.finish();
  return arm;
}

void check_arm_joint(const YamlMap& joint, std::size_t index, const std::string& name, const ArmConfig& arm) {
  const std::vector<UrdfJoint>& urdf = arm.model->joints();
  if (index < urdf.size() && urdf[index].name == name) return;
  const auto found = std::find_if(urdf.begin(), urdf.end(), [&](const UrdfJoint& j) { return j.name == name; });
  std::string why;
  if (found == urdf.end())
    why = why_not_driven(arm, name);
  else
    why = "is driven joint " + std::to_string(found - urdf.begin()) + " of " + chain(arm) + ", not " +
          std::to_string(index) + ": the joints must be listed in chain order";
  const std::string expected = index < urdf.size()
                                   ? "joint " + std::to_string(index) + " here is '" + urdf[index].name + "'"
                                   : "the URDF has only " + std::to_string(urdf.size()) + " driven joint(s)";
  joint.fail("name", "joint '" + name + "' " + why + "; allowed: the URDF's driven joints in chain order (" +
                         chain_names(arm) + "): " + expected);
}

void check_arm_joint_count(const YamlMap& map, std::string_view key, std::size_t joints, const ArmConfig& arm) {
  const std::vector<UrdfJoint>& urdf = arm.model->joints();
  if (joints >= urdf.size()) return;
  std::string missing;
  for (std::size_t j = joints; j < urdf.size(); ++j) missing += (missing.empty() ? "'" : ", '") + urdf[j].name + "'";
  map.fail(key, "lists " + std::to_string(joints) + " joint(s) but " + chain(arm) + " drives " +
                    std::to_string(urdf.size()) + " (" + chain_names(arm) + "): no entry for " + missing +
                    "; allowed: every driven joint, in chain order");
}

JointLimits merge_urdf_limits(const YamlMap& joint, const UrdfJoint& urdf, JointLimits limits) {
  YamlMap copy = joint;
  const bool given = copy.has("limits");
  char text[300];
  // A config limit that is beyond the URDF's fails at its key; an absent one becomes the URDF's.
  auto bound = [&](std::string_view key, double& value, double urdf_value, bool upper, const char* urdf_what) {
    if (!std::isfinite(urdf_value)) return;
    YamlMap l = given ? copy.map("limits") : copy;
    if (!given || !l.has(key)) {
      value = urdf_value;
      return;
    }
    if (upper ? value <= urdf_value : value >= urdf_value) return;
    std::snprintf(text, sizeof text, "%.6g is beyond the URDF's %s %.6g for joint '%s'; allowed: %s %.6g", value,
                  urdf_what, urdf_value, urdf.name.c_str(), upper ? "at most" : "at least", urdf_value);
    l.fail(key, text);
  };
  bound("min_position_rad", limits.min_position_rad, urdf.lower_rad, false, "<limit lower>");
  bound("max_position_rad", limits.max_position_rad, urdf.upper_rad, true, "<limit upper>");
  bound("max_velocity_rad_s", limits.max_velocity_rad_s, urdf.velocity_rad_s, true, "<limit velocity>");
  bound("max_torque_nm", limits.max_torque_nm, urdf.effort_nm, true, "<limit effort>");
  return limits;
}

std::vector<PendulumParams> arm_stand_ins(ArmDynamics& arm, const std::vector<UrdfJoint>& joints) {
  const std::size_t n = arm.dof();
  const std::vector<double> zero(n, 0.0);
  std::vector<double> unit(n), q(n), tau(n), g0(n);
  arm.gravity(zero, g0);
  std::vector<PendulumParams> out;
  for (std::size_t j = 0; j < n; ++j) {
    unit.assign(n, 0.0);
    unit[j] = 1.0;
    arm.inverse_dynamics(zero, zero, unit, tau);  // at rest, no friction: M(0)·e_j + g(0)
    const double inertia_kgm2 = tau[j] - g0[j];
    q.assign(n, 0.0);
    q[j] = std::numbers::pi / 2.0;
    arm.gravity(q, tau);
    out.push_back({inertia_kgm2, joints[j].damping_nms, std::abs(tau[j])});
  }
  return out;
}

std::vector<TorqueFeasibility> check_arm_torque(const YamlList& joints, const std::vector<TrajectorySpec>& specs,
                                                const std::vector<JointLimits>& limits, ArmDynamics& arm,
                                                double control_period_s, HoldCompensation compensation) {
  for (std::size_t j = 0; j < specs.size(); ++j)
    if (specs[j].torque_limit_policy == TorqueLimitPolicy::time_scale) {
      YamlMap joint = joints.map(j);
      joint.map("trajectory")
          .fail("torque_limit_policy",
                "time_scale slows a joint's moves down on its own, and with arm: the joints' "
                "torques depend on each other's motion; allowed: refuse (the default) or saturate");
    }
  const std::vector<TrajectoryTable> tables = build_arm_tables(specs, arm, control_period_s, compensation);
  char text[400];
  std::vector<TorqueFeasibility> verdicts;
  for (std::size_t j = 0; j < specs.size(); ++j) {
    const double allowed_nm = limits[j].max_torque_nm - specs[j].feedback_reserve_nm;
    const double needed_nm = tables[j].peak_feedforward_nm();
    const bool fits = needed_nm <= allowed_nm;
    verdicts.push_back(
        {fits ? TorqueVerdict::fits : TorqueVerdict::saturates, needed_nm, allowed_nm, specs[j], needed_nm});
    if (fits || specs[j].torque_limit_policy == TorqueLimitPolicy::saturate) continue;
    std::snprintf(text, sizeof text,
                  "the trajectory needs %.4g N·m (peak |u_ff| of the arm's inverse dynamics, every joint moving as "
                  "configured) but %.4g N·m are allowed (max_torque_nm %.4g − trajectory.feedback_reserve_nm %.4g); "
                  "make the moves slower",
                  needed_nm, allowed_nm, limits[j].max_torque_nm, specs[j].feedback_reserve_nm);
    YamlMap joint = joints.map(j);
    if (joint.has("limits")) joint.map("limits").fail("max_torque_nm", text);
    joint.fail("trajectory", text);  // the limit is the URDF's <limit effort>
  }
  return verdicts;
}

ArmStandIns finish_arm_joints(const YamlMap& map, const ArmConfig& arm, const std::vector<TrajectorySpec>& specs,
                              const std::vector<JointLimits>& limits, double control_period_s,
                              HoldCompensation compensation) {
  YamlMap copy = map;
  check_arm_joint_count(copy, "joints", specs.size(), arm);
  const std::unique_ptr<ArmDynamics> model = arm.model->clone();
  const std::unique_ptr<ArmDynamics> plant = arm.plant->clone();
  ArmStandIns out{arm_stand_ins(*model, arm.model->joints()), arm_stand_ins(*plant, arm.plant->joints()), {}};
  // controller_model pendulums: the feedforward is each joint's pendulum, the torque check too.
  if (arm.pendulum_controller) {
    PendulumArm pendulums(out.model);
    out.feasibility = check_arm_torque(copy.list("joints"), specs, limits, pendulums, control_period_s, compensation);
  } else {
    out.feasibility = check_arm_torque(copy.list("joints"), specs, limits, *model, control_period_s, compensation);
  }
  return out;
}

}  // namespace jointd
