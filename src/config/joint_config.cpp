#include "config/joint_config.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "config/arm_config.hpp"

namespace jointd {

namespace {
const Range kAngleRange{-kMaxAngleRad, kMaxAngleRad};
constexpr std::array<NamedValue<TorqueLimitPolicy>, 3> kTorqueLimitPolicies{
    {{"refuse", TorqueLimitPolicy::refuse},
     {"time_scale", TorqueLimitPolicy::time_scale},
     {"saturate", TorqueLimitPolicy::saturate}}};
constexpr double kSlackRad = 1e-9;
}  // namespace

PendulumParams read_pendulum(YamlMap map) {
  PendulumParams p;
  p.inertia_kgm2 = map.number("inertia_kgm2", Range::positive());
  p.damping_nms = map.number("damping_nms", Range::non_negative());
  p.gravity_torque_nm = map.number("gravity_torque_nm", Range::non_negative());
  map.finish();
  return p;
}

PendulumParams read_model(YamlMap& joint, std::size_t index) {
  if (!joint.has("model_file")) return read_pendulum(joint.map("model"));
  if (joint.has("model")) joint.fail("model_file", "give either model or model_file, not both");
  std::filesystem::path path = joint.string("model_file");
  if (path.is_relative()) path = std::filesystem::path(joint.where().file()).parent_path() / path;
  YamlMap root = load_yaml_file(path.string());
  YamlList joints = root.list("joints");
  if (index >= joints.size())
    joints.fail("has " + std::to_string(joints.size()) + " joint(s), no entry for joint " + std::to_string(index));
  YamlMap entry = joints.map(index);
  const PendulumParams model = read_pendulum(entry.map("model"));
  entry.finish();
  root.finish();
  return model;
}

PdGains read_gains(YamlMap map) {
  PdGains g;
  g.kp_nm_per_rad = map.number("kp_nm_per_rad", Range::non_negative());
  g.kd_nms_per_rad = map.number("kd_nms_per_rad", Range::non_negative());
  map.finish();
  return g;
}

JointLimits read_limits(YamlMap map) {
  JointLimits l;
  l.max_torque_nm = map.number_or("max_torque_nm", JointLimits::kOff, Range::positive());
  l.max_torque_rate_nm_s = map.number_or("max_torque_rate_nm_s", JointLimits::kOff, Range::positive());
  l.min_position_rad = map.number_or("min_position_rad", -JointLimits::kOff, kAngleRange);
  l.max_position_rad = map.number_or("max_position_rad", JointLimits::kOff, kAngleRange);
  if (map.has("min_position_rad") && map.has("max_position_rad") && l.min_position_rad >= l.max_position_rad)
    map.fail("max_position_rad",
             "must be above min_position_rad; allowed: " + Range{l.min_position_rad, kAngleRange.max, true}.describe());
  l.max_velocity_rad_s = map.number_or("max_velocity_rad_s", JointLimits::kOff, Range::positive());
  l.max_following_error_rad = map.number_or("max_following_error_rad", JointLimits::kOff, Range::positive());
  map.finish();
  return l;
}

TrajectorySpec read_trajectory(YamlMap map, double control_period_s) {
  TrajectorySpec t;
  t.initial_position_rad = map.number_or("initial_position_rad", 0.0, kAngleRange);
  // The filter must be resolvable at the control rate: its cutoff below the Nyquist frequency.
  const double nyquist_hz = 0.5 / control_period_s;
  t.filter_cutoff_hz = map.number_or("filter_cutoff_hz", 30.0, {0.0, nyquist_hz, true, true});
  t.torque_limit_policy = enum_choice_or(map, "torque_limit_policy", TorqueLimitPolicy::refuse, kTorqueLimitPolicies);
  t.feedback_reserve_nm = map.number_or("feedback_reserve_nm", 0.0, Range::non_negative());
  YamlList moves = map.list("moves");
  if (moves.size() == 0) moves.fail("a trajectory needs at least one move");
  for (std::size_t i = 0; i < moves.size(); ++i) t.moves.push_back(read_move(moves.map(i), control_period_s));
  map.finish();
  return t;
}

std::string degrees_hint(const TrajectorySpec& trajectory) {
  for (std::size_t i = 0; i < trajectory.moves.size(); ++i) {
    const double target_rad = trajectory.moves[i].target_rad;
    if (std::abs(target_rad) <= 2.0 * std::numbers::pi) continue;
    char text[200];
    std::snprintf(text, sizeof text,
                  " (moves[%zu].target_rad %.6g is more than 2π: degrees by mistake? %.6g° is %.6g rad)", i, target_rad,
                  target_rad, target_rad * std::numbers::pi / 180.0);
    return text;
  }
  return "";
}

void check_joint_positions(const YamlMap& joint, const TrajectorySpec& trajectory, const JointLimits& limits) {
  char text[400];
  YamlMap copy = joint;  // map() marks keys as read; the caller's map stays as it is
  YamlMap spec = copy.map("trajectory");
  // Fails at `key` of `map` when `position_rad` (what `what` names) is outside the soft limits.
  auto check = [&](YamlMap& map, std::string_view key, const char* what, double position_rad) {
    const bool below = position_rad < limits.min_position_rad - kSlackRad;
    const bool above = position_rad > limits.max_position_rad + kSlackRad;
    if (!below && !above) return;
    std::snprintf(text, sizeof text,
                  "%s %.6g rad is %s limits.%s %.6g: the run would stop with a position_limit fault%s; allowed: "
                  "positions within [%.6g, %.6g]",
                  what, position_rad, below ? "below" : "above", below ? "min_position_rad" : "max_position_rad",
                  below ? limits.min_position_rad : limits.max_position_rad, degrees_hint(trajectory).c_str(),
                  limits.min_position_rad, limits.max_position_rad);
    map.fail(key, text);
  };
  if (spec.has("initial_position_rad"))
    check(spec, "initial_position_rad", "the initial position", trajectory.initial_position_rad);
  else
    check(spec, "moves", "the initial position (initial_position_rad's default)", trajectory.initial_position_rad);
  YamlList moves = spec.list("moves");
  for (std::size_t i = 0; i < trajectory.moves.size(); ++i) {
    YamlMap move = moves.map(i);
    check(move, "target_rad", "the target", trajectory.moves[i].target_rad);
  }
}

TorqueFeasibility check_joint_torque(const YamlMap& joint, const TrajectorySpec& trajectory,
                                     const PendulumParams& model, const JointLimits& limits, double control_period_s,
                                     HoldCompensation compensation) {
  if (trajectory_ticks(trajectory, control_period_s) > kMaxRunSamples) {
    TorqueFeasibility unchecked;  // too long to tabulate: check_run_size rejects the whole run
    unchecked.spec = trajectory;
    return unchecked;
  }
  TorqueFeasibility f = check_torque_feasibility(trajectory, model, limits, control_period_s, compensation);
  if (f.accepted()) return f;
  char budget[400];
  std::snprintf(budget, sizeof budget,
                "the trajectory needs %.4g N·m (peak |u_ff| of the model's inverse dynamics) but %.4g N·m are "
                "allowed (max_torque_nm %.4g − trajectory.feedback_reserve_nm %.4g)%s",
                f.needed_nm, f.allowed_nm, limits.max_torque_nm, trajectory.feedback_reserve_nm,
                degrees_hint(trajectory).c_str());
  const std::string remedy =
      f.verdict == TorqueVerdict::too_fast
          ? "; make the moves slower or set trajectory.torque_limit_policy: time_scale"
          : "; no duration fits: the limit is below the torque that holds the path against gravity";
  YamlMap copy = joint;  // map() marks keys as read; the caller's map stays as it is
  copy.map("limits").fail("max_torque_nm", budget + remedy);
}

void check_joint_state_limits(const YamlMap& joint, const TrajectorySpec& trajectory, const PendulumParams& model,
                              const JointLimits& limits, double control_period_s) {
  const bool position_on =
      limits.min_position_rad != -JointLimits::kOff || limits.max_position_rad != JointLimits::kOff;
  if (!position_on && limits.max_velocity_rad_s == JointLimits::kOff) return;
  if (trajectory_ticks(trajectory, control_period_s) > kMaxRunSamples) return;  // check_run_size rejects it
  const TrajectoryTable table(trajectory, model, control_period_s);
  // The move in progress at t: its start delay, pulse and dwell (the tail after the last: the last).
  auto move_at = [&](double t_s) {
    double end_s = 0.0;
    for (std::size_t i = 0; i < trajectory.moves.size(); ++i) {
      const MoveSpec& m = trajectory.moves[i];
      end_s += m.start_delay_s + m.duration_s + m.dwell_s;
      if (t_s < end_s) return i;
    }
    return trajectory.moves.size() - 1;
  };
  char text[400];
  YamlMap copy = joint;  // map() marks keys as read; the caller's map stays as it is
  YamlMap spec = copy.map("trajectory");
  for (std::size_t k = 0; k < table.size(); ++k) {
    const TrajectorySample& s = table.at(k);
    const double t_s = static_cast<double>(k) * control_period_s;
    // kSlackRad: a target exactly at a limit is not refused for the rounding of the filter's tail.
    const bool below = s.position_rad < limits.min_position_rad - kSlackRad;
    const bool above = s.position_rad > limits.max_position_rad + kSlackRad;
    if (below || above) {
      std::snprintf(text, sizeof text,
                    "the trajectory's θ_d reaches %.6g rad at t = %.4g s, %s limits.%s %.6g: the run would stop "
                    "there with a position_limit fault; allowed: positions within [%.6g, %.6g]",
                    s.position_rad, t_s, below ? "below" : "above", below ? "min_position_rad" : "max_position_rad",
                    below ? limits.min_position_rad : limits.max_position_rad, limits.min_position_rad,
                    limits.max_position_rad);
      spec.list("moves").map(move_at(t_s)).fail("target_rad", text);
    }
    if (std::abs(s.velocity_rad_s) > limits.max_velocity_rad_s) {
      std::snprintf(text, sizeof text,
                    "the trajectory's θ̇_d reaches %.4g rad/s at t = %.4g s, above limits.max_velocity_rad_s %.4g: "
                    "the run would stop there with a velocity_limit fault; allowed: a longer duration_s (the peak "
                    "velocity scales with 1/duration_s)",
                    std::abs(s.velocity_rad_s), t_s, limits.max_velocity_rad_s);
      spec.list("moves").map(move_at(t_s)).fail("duration_s", text);
    }
  }
}

void check_run_size(std::size_t ticks, std::size_t joints, double control_period_s, const YamlMap& map,
                    std::string_view key) {
  if (ticks * joints <= kMaxRunSamples) return;
  char text[256];
  std::snprintf(text, sizeof text,
                "the run is %zu ticks (%.6g s at %g s) x %zu joint(s) = %.3g trajectory samples; allowed: at most "
                "%zu (precomputed at start-up, %zu bytes each): shorten the moves or hold_s, or lengthen "
                "control_period_s",
                ticks, static_cast<double>(ticks) * control_period_s, control_period_s, joints,
                static_cast<double>(ticks) * static_cast<double>(joints), kMaxRunSamples, sizeof(TrajectorySample));
  map.fail(key, text);
}

CommonJoint read_common_joint(YamlMap& j, std::size_t index, const CommonJointOptions& options) {
  CommonJoint joint;
  if (options.arm_joint) {
    for (const char* key : {"model", "model_file", "plant"})
      if (j.has(key))
        j.fail(key,
               "with arm: the joint's dynamics are the URDF's (arm.urdf; the simulated arm's: arm.plant_urdf); "
               "allowed: no model, model_file or plant");
  } else {
    joint.model = read_model(j, index);
  }
  joint.gains = read_gains(j.map("gains"));
  joint.trajectory = options.has_trajectory ? read_trajectory(j.map("trajectory"), options.control_period_s)
                                            : hold_at(0.0);  // replaced by a hold at the measured position
  if (j.has("limits")) joint.limits = read_limits(j.map("limits"));
  if (options.arm_joint) joint.limits = merge_urdf_limits(j, *options.arm_joint, joint.limits);
  if (options.needs_max_torque && joint.limits.max_torque_nm == JointLimits::kOff)
    j.fail("limits", "a joint on a real drive needs limits.max_torque_nm (N·m, > 0): every command is saturated to it");
  // Where the joint goes before what it takes to get there: a target beyond a soft limit (or in
  // degrees) is that mistake, not a torque problem.
  if (options.check_state_limits) check_joint_positions(j, joint.trajectory, joint.limits);
  if (options.arm_joint)
    joint.feasibility.spec = joint.trajectory;  // the whole arm's: check_arm_torque
  else
    joint.feasibility = check_joint_torque(j, joint.trajectory, joint.model, joint.limits, options.control_period_s,
                                           options.compensation);
  joint.trajectory = joint.feasibility.spec;
  if (options.check_state_limits)
    check_joint_state_limits(j, joint.trajectory, joint.model, joint.limits, options.control_period_s);
  if (options.has_plant && !options.arm_joint) joint.plant = read_pendulum(j.map("plant"));
  return joint;
}

HoldCompensation read_compensation(YamlMap& map, int default_delay_ticks) {
  HoldCompensation c;
  if (!map.has("compensation")) return c;
  YamlMap m = map.map("compensation");
  c.enabled = true;
  c.delay_ticks = static_cast<int>(m.integer_or("delay_ticks", default_delay_ticks, 0, kMaxDelayTicks));
  m.finish();
  return c;
}

MoveSpec read_move(YamlMap m, double control_period_s) {
  MoveSpec move;
  move.target_rad = m.number("target_rad", kAngleRange);
  move.duration_s = m.number("duration_s", {control_period_s, kMaxDurationS, false, false});
  move.start_delay_s = m.number_or("start_delay_s", move.duration_s / 2.0, {0.0, kMaxDurationS});
  move.dwell_s = m.number_or("dwell_s", 0.0, {0.0, kMaxDurationS});
  m.finish();
  return move;
}

std::vector<std::string> controller_mode_names() { return {"feedback", "feedforward", "combined"}; }

ControllerMode read_controller_mode(YamlMap& map, std::string_view key) {
  return *controller_mode_from_string(map.choice(key, controller_mode_names()));
}

}  // namespace jointd
