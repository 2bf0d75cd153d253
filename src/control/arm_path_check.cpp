#include "control/arm_path_check.hpp"

#include <cmath>
#include <cstdio>

#include "trajectory/arm_trajectory.hpp"

namespace jointd {

namespace {

constexpr double kSlackRad = 1e-9;

}  // namespace

std::optional<PathViolation> check_arm_path(const std::vector<TrajectorySpec>& specs,
                                            const std::vector<ArmPathJoint>& joints, ArmDynamics& arm,
                                            double period_s) {
  // The desired motion only: the tables' feedforward (of a pendulum) is not used, the arm's is.
  std::vector<TrajectoryTable> tables;
  std::size_t ticks = 0;
  for (const TrajectorySpec& s : specs) {
    tables.emplace_back(s, PendulumParams{}, period_s);
    ticks = std::max(ticks, tables.back().size());
  }
  const std::size_t n = joints.size();
  std::vector<double> q(n), qd(n), qdd(n), tau(n);
  char text[300];
  for (std::size_t k = 0; k < ticks; ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      const TrajectorySample& s = tables[j].at(k);
      q[j] = s.position_rad;
      qd[j] = s.velocity_rad_s;
      qdd[j] = s.acceleration_rad_s2;
    }
    arm.inverse_dynamics(q, qd, qdd, tau);
    const double t_s = static_cast<double>(k) * period_s;
    for (std::size_t j = 0; j < n; ++j) {
      const JointLimits& l = joints[j].limits;
      const char* name = joints[j].name.c_str();
      if (q[j] < l.min_position_rad - kSlackRad || q[j] > l.max_position_rad + kSlackRad) {
        const bool below = q[j] < l.min_position_rad;
        std::snprintf(text, sizeof text, "joint %s: θ_d reaches %.6g rad at t = %.4g s, %s limits.%s %.6g", name, q[j],
                      t_s, below ? "below" : "above", below ? "min_position_rad" : "max_position_rad",
                      below ? l.min_position_rad : l.max_position_rad);
        return PathViolation{k, text};
      }
      if (std::abs(qd[j]) > l.max_velocity_rad_s) {
        std::snprintf(text, sizeof text,
                      "joint %s: |θ̇_d| reaches %.4g rad/s at t = %.4g s, above limits.max_velocity_rad_s %.4g", name,
                      std::abs(qd[j]), t_s, l.max_velocity_rad_s);
        return PathViolation{k, text};
      }
      if (!(std::abs(tau[j]) <= l.max_torque_nm)) {
        std::snprintf(text, sizeof text,
                      "joint %s: the arm's inverse dynamics needs %.4g N·m at t = %.4g s, above limits.max_torque_nm "
                      "%.4g",
                      name, std::abs(tau[j]), t_s, l.max_torque_nm);
        return PathViolation{k, text};
      }
    }
  }
  return std::nullopt;
}

std::optional<WaypointError> check_waypoints(const std::vector<Waypoint>& waypoints,
                                             const std::vector<ArmPathJoint>& joints, ArmDynamics& arm,
                                             double period_s) {
  if (auto e = check_waypoint_form(waypoints, joints.size(), period_s)) return e;
  // The waypoints' own positions first: the plainest message for the plainest mistake.
  char text[300];
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const JointLimits& l = joints[j].limits;
      const double p = waypoints[i].positions_rad[j];
      if (p >= l.min_position_rad - kSlackRad && p <= l.max_position_rad + kSlackRad) continue;
      const bool below = p < l.min_position_rad;
      std::snprintf(text, sizeof text,
                    "waypoint %zu (t_s %.6g): joint %s: positions_rad[%zu] %.6g is %s limits.%s %.6g; allowed: "
                    "positions within [%.6g, %.6g]",
                    i, waypoints[i].t_s, joints[j].name.c_str(), j, p, below ? "below" : "above",
                    below ? "min_position_rad" : "max_position_rad", below ? l.min_position_rad : l.max_position_rad,
                    l.min_position_rad, l.max_position_rad);
      return WaypointError{i, text};
    }
  const auto v = check_arm_path(waypoint_trajectories(waypoints, joints.size()), joints, arm, period_s);
  if (!v) return std::nullopt;
  const double t_s = static_cast<double>(v->tick) * period_s;
  std::size_t i = segment_of(waypoints, t_s);
  // A sample on a waypoint is named as that waypoint; a sample between two, as their segment.
  if (std::abs(waypoints[i + 1].t_s - t_s) < period_s / 2) ++i;
  if (std::abs(waypoints[i].t_s - t_s) < period_s / 2)
    std::snprintf(text, sizeof text, "waypoint %zu (t_s %.6g): ", i, waypoints[i].t_s);
  else
    std::snprintf(text, sizeof text, "between waypoint %zu (t_s %.6g) and %zu (t_s %.6g): ", i, waypoints[i].t_s, i + 1,
                  waypoints[i + 1].t_s);
  return WaypointError{i, text + v->message +
                              "; allowed: waypoints within the joint's limits, further apart in time where the path "
                              "is too fast"};
}

}  // namespace jointd
