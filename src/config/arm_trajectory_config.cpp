#include "config/arm_trajectory_config.hpp"

#include "model/pendulum_arm.hpp"
#include "trajectory/arm_trajectory.hpp"
#include "trajectory/trajectory_bounds.hpp"

namespace jointd {

namespace {

const Range kAngleRange{-kMaxAngleRad, kMaxAngleRad};

std::vector<double> read_numbers(YamlMap& map, std::string_view key, std::size_t count, const Range& allowed) {
  YamlList list = map.list(key);
  if (list.size() != count)
    list.fail(std::to_string(list.size()) + " value(s); allowed: " + std::to_string(count) + " (one per joint)");
  std::vector<double> values;
  for (std::size_t i = 0; i < count; ++i) values.push_back(list.number(i, allowed));
  return values;
}

std::vector<ArmMove> read_arm_moves(YamlList list, std::size_t joints, double control_period_s) {
  if (list.size() == 0) list.fail("list at least one move of the arm");
  std::vector<ArmMove> moves;
  for (std::size_t i = 0; i < list.size(); ++i) {
    YamlMap m = list.map(i);
    ArmMove move;
    move.to_rad = read_numbers(m, "to_rad", joints, kAngleRange);
    move.duration_s = m.number("duration_s", {control_period_s, kMaxDurationS, false, false});
    move.start_delay_s = m.number_or("start_delay_s", move.duration_s / 2.0, {0.0, kMaxDurationS});
    move.dwell_s = m.number_or("dwell_s", 0.0, {0.0, kMaxDurationS});
    m.finish();
    moves.push_back(move);
  }
  return moves;
}

// The move of `moves` in progress at t_s (its start delay, pulse and dwell; past the end, the last).
std::size_t move_at(const std::vector<ArmMove>& moves, double t_s) {
  double end_s = 0.0;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    end_s += moves[i].start_delay_s + moves[i].duration_s + moves[i].dwell_s;
    if (t_s < end_s) return i;
  }
  return moves.size() - 1;
}

}  // namespace

bool has_arm_trajectory(const YamlMap& map) { return map.has("arm_moves") || map.has("waypoints"); }

std::vector<Waypoint> read_waypoints(YamlList list, std::size_t joints) {
  std::vector<Waypoint> waypoints;
  for (std::size_t i = 0; i < list.size(); ++i) {
    YamlMap w = list.map(i);
    Waypoint p;
    p.t_s = w.number("t_s", {0.0, kMaxDurationS});
    p.positions_rad = read_numbers(w, "positions_rad", joints, kAngleRange);
    if (w.has("velocities_rad_s")) p.velocities_rad_s = read_numbers(w, "velocities_rad_s", joints, Range::any());
    w.finish();
    waypoints.push_back(std::move(p));
  }
  return waypoints;
}

std::vector<TorqueFeasibility> read_arm_trajectory(YamlMap& map, const std::vector<ArmPathJoint>& joints,
                                                   const std::vector<PendulumParams>& models,
                                                   const ArmDynamics* arm_model, double control_period_s,
                                                   HoldCompensation compensation) {
  if (map.has("arm_moves") && map.has("waypoints"))
    map.fail("waypoints", "a config has arm_moves or waypoints, not both; allowed: one of them");
  const std::unique_ptr<ArmDynamics> checked = arm_model ? arm_model->clone() : std::make_unique<PendulumArm>(models);
  ArmDynamics& arm = *checked;
  std::vector<TrajectorySpec> specs;
  if (map.has("arm_moves")) {
    YamlList list = map.list("arm_moves");
    const std::vector<ArmMove> moves = read_arm_moves(list, joints.size(), control_period_s);
    specs = arm_move_trajectories(moves, std::vector<double>(joints.size(), 0.0), 30.0);
    // Too long to tabulate: check_run_size rejects the whole run with its own message.
    if (trajectory_ticks(specs.front(), control_period_s) * joints.size() <= kMaxRunSamples)
      if (const auto v = check_arm_path(specs, joints, arm, control_period_s))
        list.fail_at(move_at(moves, static_cast<double>(v->tick) * control_period_s),
                     v->message +
                         "; allowed: targets within the joints' limits, a longer duration_s where the move "
                         "is too fast");
  } else {
    YamlList list = map.list("waypoints");
    const std::vector<Waypoint> waypoints = read_waypoints(list, joints.size());
    if (const auto e = check_waypoints(waypoints, joints, arm, control_period_s))
      e->waypoint < list.size() ? list.fail_at(e->waypoint, e->message) : list.fail(e->message);
    specs = waypoint_trajectories(waypoints, joints.size());
  }
  std::vector<TorqueFeasibility> verdicts;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    TorqueFeasibility f;
    f.spec = specs[j];
    f.allowed_nm = joints[j].limits.max_torque_nm;
    if (trajectory_ticks(specs[j], control_period_s) <= kMaxRunSamples)
      f.needed_nm = f.scaled_needed_nm =
          TrajectoryTable(specs[j], models[j], control_period_s, compensation).peak_feedforward_nm();
    verdicts.push_back(f);
  }
  return verdicts;
}

}  // namespace jointd
