#pragma once
// A path through timed waypoints of the whole arm (the config's `waypoints:`, the control
// socket's `trajectory` command), interpolated C² by one quintic per segment and joint
// (trajectory/quintic.hpp):
//   velocities  as given; where not given, estimated per joint from the two segments' mean
//               slopes s = Δq/Δt around the waypoint: their mean when both have the same sign,
//               0 when they differ or one is 0 (a waypoint at a local extreme is not overshot);
//               0 at the first and the last waypoint (the arm starts and ends at rest: given
//               velocities there must be 0).
//   accelerations  0 at the first and last waypoint; inside, the central difference of the
//               waypoints' velocities, (v_{i+1} − v_{i−1}) / (t_{i+1} − t_{i−1}). Both segments
//               at a waypoint share it, so the path is C² (q, q̇, q̈ continuous).
// The first waypoint is at t_s = 0 (where the arm is when the path starts); times increase by at
// least one control period. Pure; building allocates (start-up, or the service handler's thread).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "trajectory/quintic.hpp"

namespace jointd {

/// One waypoint of the arm: every joint's position (and velocity, optionally) at t_s.
struct Waypoint {
  double t_s = 0.0;
  std::vector<double> positions_rad;     ///< one per joint
  std::vector<double> velocities_rad_s;  ///< one per joint, or empty: estimated
};

/// One joint's state at one waypoint, velocity and acceleration resolved.
struct Knot {
  double t_s = 0.0;
  JointMotion motion;
};

/// A form error of a list of waypoints: which waypoint (index) and what is wrong.
struct WaypointError {
  std::size_t waypoint = 0;
  std::string message;  ///< names the waypoint (index and t_s), the field and what is allowed
};

/// Checks the form of `waypoints` for `joints` joints at this control period: at least two;
/// the first at t_s = 0; times increasing by ≥ period_s, the last ≤ kMaxDurationS and at most
/// kMaxRunSamples / joints samples; one position per joint (and one velocity, when given), all
/// finite, positions within ±kMaxAngleRad; the first and last velocities 0.
std::optional<WaypointError> check_waypoint_form(const std::vector<Waypoint>& waypoints, std::size_t joints,
                                                 double period_s);

/// Joint j's knots, velocities and accelerations resolved as above. Precondition: the form checked.
std::vector<Knot> joint_knots(const std::vector<Waypoint>& waypoints, std::size_t joint);

/// q, q̇, q̈ of the quintic spline through `knots` at t_s (before the first knot: the first;
/// after the last: the last). `segment` is a hint, the segment of the previous call (start at
/// 0); evaluating at increasing times is then O(1) each.
JointMotion spline_at(const std::vector<Knot>& knots, double t_s, std::size_t& segment) noexcept;

/// The index of the waypoint whose segment holds t_s (the last segment's start past the end).
std::size_t segment_of(const std::vector<Waypoint>& waypoints, double t_s) noexcept;

}  // namespace jointd
