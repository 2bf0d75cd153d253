#include "trajectory/waypoint_path.hpp"

#include <cmath>
#include <cstdio>

#include "trajectory/trajectory_bounds.hpp"

namespace jointd {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string where(const std::vector<Waypoint>& waypoints, std::size_t i) {
  return "waypoint " + std::to_string(i) + " (t_s " + number(waypoints[i].t_s) + ")";
}

}  // namespace

std::optional<WaypointError> check_waypoint_form(const std::vector<Waypoint>& waypoints, std::size_t joints,
                                                 double period_s) {
  if (waypoints.size() < 2)
    return WaypointError{0, std::to_string(waypoints.size()) +
                                " waypoint(s); allowed: at least 2 (the first at t_s 0, where the arm starts)"};
  const std::string per_joint = "; allowed: " + std::to_string(joints) + " (one per joint)";
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    auto fail = [&](const std::string& what) { return WaypointError{i, where(waypoints, i) + ": " + what}; };
    if (!std::isfinite(w.t_s)) return WaypointError{i, "waypoint " + std::to_string(i) + ": t_s is not finite"};
    if (i == 0 && w.t_s != 0.0)
      return fail("the first waypoint's t_s is " + number(w.t_s) + "; allowed: 0 (where the arm is when it starts)");
    if (i > 0 && !(w.t_s - waypoints[i - 1].t_s >= period_s * (1.0 - 1e-9)))
      return fail("t_s is not at least one control period (" + number(period_s) + " s) after waypoint " +
                  std::to_string(i - 1) + "'s " + number(waypoints[i - 1].t_s) + "; allowed: increasing times");
    if (w.t_s > kMaxDurationS) return fail("t_s is above " + number(kMaxDurationS) + " s");
    if (w.positions_rad.size() != joints)
      return fail(std::to_string(w.positions_rad.size()) + " positions_rad" + per_joint);
    if (!w.velocities_rad_s.empty() && w.velocities_rad_s.size() != joints)
      return fail(std::to_string(w.velocities_rad_s.size()) + " velocities_rad_s" + per_joint + ", or none");
    for (std::size_t j = 0; j < joints; ++j) {
      const double p = w.positions_rad[j];
      if (!std::isfinite(p) || std::abs(p) > kMaxAngleRad)
        return fail("positions_rad[" + std::to_string(j) + "] is " + number(p) + "; allowed: a finite angle within ±" +
                    number(kMaxAngleRad) + " rad");
      if (w.velocities_rad_s.empty()) continue;
      const double v = w.velocities_rad_s[j];
      if (!std::isfinite(v)) return fail("velocities_rad_s[" + std::to_string(j) + "] is not finite");
      if ((i == 0 || i + 1 == waypoints.size()) && v != 0.0)
        return fail("velocities_rad_s[" + std::to_string(j) + "] is " + number(v) +
                    "; allowed: 0 at the first and the last waypoint (the arm starts and ends at rest)");
    }
  }
  const double samples = std::floor(waypoints.back().t_s / period_s) + 2.0;
  if (samples * static_cast<double>(joints) > static_cast<double>(kMaxRunSamples))
    return WaypointError{waypoints.size() - 1,
                         where(waypoints, waypoints.size() - 1) + ": the path is " + number(samples) + " ticks x " +
                             std::to_string(joints) + " joint(s); allowed: at most " + std::to_string(kMaxRunSamples) +
                             " samples (precomputed at start-up): a shorter path or a longer control period"};
  return std::nullopt;
}

std::vector<Knot> joint_knots(const std::vector<Waypoint>& waypoints, std::size_t joint) {
  const std::size_t n = waypoints.size();
  std::vector<Knot> knots(n);
  for (std::size_t i = 0; i < n; ++i) knots[i] = {waypoints[i].t_s, {waypoints[i].positions_rad[joint], 0.0, 0.0}};
  auto slope = [&](std::size_t i) {  // of segment i → i+1
    return (knots[i + 1].motion.position_rad - knots[i].motion.position_rad) / (knots[i + 1].t_s - knots[i].t_s);
  };
  for (std::size_t i = 1; i + 1 < n; ++i) {
    double& v = knots[i].motion.velocity_rad_s;
    if (!waypoints[i].velocities_rad_s.empty()) {
      v = waypoints[i].velocities_rad_s[joint];
    } else {
      const double before = slope(i - 1), after = slope(i);
      v = before * after > 0.0 ? 0.5 * (before + after) : 0.0;
    }
  }
  for (std::size_t i = 1; i + 1 < n; ++i)
    knots[i].motion.acceleration_rad_s2 = (knots[i + 1].motion.velocity_rad_s - knots[i - 1].motion.velocity_rad_s) /
                                          (knots[i + 1].t_s - knots[i - 1].t_s);
  return knots;
}

JointMotion spline_at(const std::vector<Knot>& knots, double t_s, std::size_t& segment) noexcept {
  if (t_s <= knots.front().t_s) return {knots.front().motion.position_rad, 0.0, 0.0};
  if (t_s >= knots.back().t_s) return {knots.back().motion.position_rad, 0.0, 0.0};
  if (segment + 1 >= knots.size() || knots[segment].t_s > t_s) segment = 0;
  while (knots[segment + 1].t_s < t_s) ++segment;
  const Knot& a = knots[segment];
  const Knot& b = knots[segment + 1];
  return Quintic(a.motion, b.motion, b.t_s - a.t_s).at(t_s - a.t_s);
}

std::size_t segment_of(const std::vector<Waypoint>& waypoints, double t_s) noexcept {
  std::size_t i = 0;
  while (i + 2 < waypoints.size() && waypoints[i + 1].t_s <= t_s) ++i;
  return i;
}

}  // namespace jointd
