#pragma once
// The desired trajectory of a stop — `jointctl stop` in service mode, and a fault's controlled
// stop — from a start state θ0, v0, a0 to rest, with no step in any of them. `jointctl stop` and a
// stop request start from the desired state the loop is following; a controlled stop after a
// following error or a limit starts from the measured state with a0 = 0 (θ_d is not where the arm
// is then, and its measured acceleration is not known), so that |θ̇_d| ≤ |v0| all the way. The velocity is the cubic
// Hermite curve from (v0, a0) at t = 0 to (0, 0) at t = T (s = t/T):
//   θ̇_d(t) = v0·(2s³ − 3s² + 1) + T·a0·(s³ − 2s² + s)
//   θ_d(t)  = θ0 + T·[v0·(s⁴/2 − s³ + s) + T·a0·(s⁴/4 − 2s³/3 + s²/2)]
//   θ̈_d(t) = v0·(6s² − 6s)/T + a0·(3s² − 4s + 1)
// so |θ̈_d| ≤ 1.5·|v0|/T + |a0|, and it comes to rest at θ0 + T·(v0/2 + T·a0/12). From t = T on it
// holds there, with θ̇_d = θ̈_d = 0 and the model's static torque at the held position as its
// feedforward (mgl_e·sin θ_rest): a hold never carries an inertia or damping term.
//
// The feedforward is the model's inverse dynamics (eq. 24) along the curve, or, with
// HoldCompensation, as trajectory_table.hpp builds its samples: the reference d ticks ahead and
// the feedforward averaged over [t_{k+d}, t_{k+d+1}] (Simpson's rule for ⟨sin θ⟩).
//
// Everything here is fixed-size arithmetic: noexcept, no allocation, real-time safe.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "control/joint_limits.hpp"
#include "model/arm_dynamics.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

class StopProfile {
 public:
  StopProfile() noexcept = default;
  /// A stop from `from` (a table's sample: its position, velocity and acceleration) taking
  /// duration_s (> 0) to come to rest.
  StopProfile(const TrajectorySample& from, double duration_s) noexcept
      : theta0_rad_(from.position_rad),
        v0_rad_s_(from.velocity_rad_s),
        a0_rad_s2_(from.acceleration_rad_s2),
        duration_s_(duration_s) {}

  /// The duration for a stop from `from` that needs at most max_deceleration_rad_s2 beyond the
  /// acceleration it starts with: at least min_duration_s.
  static double duration_for(const TrajectorySample& from, double min_duration_s,
                             double max_deceleration_rad_s2) noexcept {
    const double needed_s =
        max_deceleration_rad_s2 > 0.0 ? 1.5 * std::abs(from.velocity_rad_s) / max_deceleration_rad_s2 : 0.0;
    return std::max(min_duration_s, needed_s);
  }

  double duration_s() const noexcept { return duration_s_; }
  double rest_position_rad() const noexcept { return position_rad(duration_s_); }

  double position_rad(double t_s) const noexcept {
    const double s = phase(t_s), T = duration_s_;
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s;
    return theta0_rad_ +
           T * (v0_rad_s_ * (s4 / 2.0 - s3 + s) + T * a0_rad_s2_ * (s4 / 4.0 - 2.0 * s3 / 3.0 + s2 / 2.0));
  }
  double velocity_rad_s(double t_s) const noexcept {
    const double s = phase(t_s);
    const double s2 = s * s, s3 = s2 * s;
    return v0_rad_s_ * (2.0 * s3 - 3.0 * s2 + 1.0) + duration_s_ * a0_rad_s2_ * (s3 - 2.0 * s2 + s);
  }
  double acceleration_rad_s2(double t_s) const noexcept {
    if (t_s >= duration_s_) return 0.0;
    const double s = phase(t_s);
    return v0_rad_s_ * (6.0 * s * s - 6.0 * s) / duration_s_ + a0_rad_s2_ * (3.0 * s * s - 4.0 * s + 1.0);
  }

  /// The loop's sample at tick k of the stop (t = k·period_s), as a table would hold it.
  TrajectorySample sample(std::size_t k, double period_s, const PendulumParams& model,
                          HoldCompensation compensation) const noexcept {
    const double t = static_cast<double>(k) * period_s;
    TrajectorySample out;
    out.position_rad = position_rad(t);
    out.velocity_rad_s = velocity_rad_s(t);
    out.acceleration_rad_s2 = acceleration_rad_s2(t);
    if (!compensation.enabled) {
      out.feedforward_nm = inverse_dynamics_nm(model, out.position_rad, out.velocity_rad_s, out.acceleration_rad_s2);
      out.reference_position_rad = out.position_rad;
      out.reference_velocity_rad_s = out.velocity_rad_s;
      return out;
    }
    const double a = t + compensation.delay_ticks * period_s, b = a + period_s;
    out.reference_position_rad = position_rad(a);
    out.reference_velocity_rad_s = velocity_rad_s(a);
    const double mean_sin =
        (std::sin(position_rad(a)) + 4.0 * std::sin(position_rad((a + b) / 2.0)) + std::sin(position_rad(b))) / 6.0;
    out.feedforward_nm = mean_inverse_dynamics_nm(model, position_rad(b) - position_rad(a),
                                                  velocity_rad_s(b) - velocity_rad_s(a), mean_sin, period_s);
    return out;
  }

 private:
  double phase(double t_s) const noexcept { return std::clamp(t_s / duration_s_, 0.0, 1.0); }

  double theta0_rad_ = 0.0;
  double v0_rad_s_ = 0.0;
  double a0_rad_s2_ = 0.0;
  double duration_s_ = 1.0;
};

/// The whole arm's feedforward at tick k of every joint's stop (t = k·period_s), into out_nm: the
/// arm's inverse dynamics along the stops, or with HoldCompensation its mean over
/// [t_{k+d}, t_{k+d+1}] by Simpson's rule, as trajectory/arm_tables.hpp builds a table's; past the
/// stops' end that is g(q) at the rest positions. What replaces sample()'s per-joint feedforward
/// when the loop has an arm model. Real-time safe: `arm` is the loop's own clone.
inline void arm_stop_feedforward(ArmDynamics& arm, const JointArray<StopProfile>& stops, std::size_t k, double period_s,
                                 HoldCompensation compensation, JointArray<double>& out_nm) noexcept {
  const std::size_t n = stops.size();
  JointArray<double> q(n), qd(n), qdd(n), tau(n);
  auto at = [&](double t_s) {
    for (std::size_t j = 0; j < n; ++j) {
      q[j] = stops[j].position_rad(t_s);
      qd[j] = stops[j].velocity_rad_s(t_s);
      qdd[j] = stops[j].acceleration_rad_s2(t_s);
    }
    arm.inverse_dynamics({q.begin(), n}, {qd.begin(), n}, {qdd.begin(), n}, {tau.begin(), n});
  };
  const double t = static_cast<double>(k) * period_s;
  if (!compensation.enabled) {
    at(t);
    for (std::size_t j = 0; j < n; ++j) out_nm[j] = tau[j];
    return;
  }
  const double a = t + compensation.delay_ticks * period_s;
  for (std::size_t j = 0; j < n; ++j) out_nm[j] = 0.0;
  for (int m = 0; m < 3; ++m) {
    at(a + 0.5 * m * period_s);
    const double w = m == 1 ? 4.0 / 6.0 : 1.0 / 6.0;
    for (std::size_t j = 0; j < n; ++j) out_nm[j] += w * tau[j];
  }
}

/// The deceleration a stop may plan for a joint: half the torque its limit leaves beyond the worst
/// gravity load, through the model's inertia (the rest stays free for the feedback and the
/// damping); 0, no bound, when the torque is unlimited; the smallest positive figure when the
/// gravity load takes all of it.
inline double stop_deceleration_rad_s2(const JointLimits& limits, const PendulumParams& model) noexcept {
  if (!std::isfinite(limits.max_torque_nm)) return 0.0;
  const double spare_nm = limits.max_torque_nm - std::abs(model.gravity_torque_nm);
  return spare_nm > 0.0 ? 0.5 * spare_nm / model.inertia_kgm2 : std::numeric_limits<double>::min();
}

/// The decelerations a stop of the whole arm may plan, into out_rad_s2, one per joint (0: no
/// bound, the torque unlimited; the smallest positive figure when gravity takes all of the
/// joint's torque), for stops from `from` at least min_duration_s long. From the arm at the start
/// positions q0: M(q0) column by column (inverse_dynamics with a unit acceleration at q̇ = 0, less
/// g(q0)) and g(q0). Joint i alone could decelerate by own_i = (limit_i − |g_i(q0)|) / M_ii; the
/// shortest stop asks need_i = 1.5·|v0_i| / min_duration_s of it. Every joint gets
/// a_i = min(need_i, s·own_i) with one scale s ≤ ½, the largest that keeps the inertial torque
/// each joint is asked for, Σ_i |M_ji(q0)|·a_i, within half of what its limit leaves beyond
/// gravity: the coupling is bounded by the row sums, and the other half stays free for the
/// feedback, the damping, the Coriolis torques and the change of M and g along the stop, as for
/// a single joint. Independent joints (diagonal M) get s = ½: stop_deceleration_rad_s2 at q0.
/// Real-time safe: `arm` is the loop's own clone, and the workspace is fixed-size.
inline void arm_stop_decelerations(ArmDynamics& arm, const JointArray<TrajectorySample>& from,
                                   const JointArray<double>& max_torque_nm, double min_duration_s,
                                   JointArray<double>& out_rad_s2) noexcept {
  const std::size_t n = from.size();
  JointArray<double> q(n), zero(n), unit(n), g(n), tau(n), spare_nm(n), own(n), need(n);
  JointArray<JointArray<double>> m(n);  // m[j][i] = M_ji(q0)
  for (std::size_t j = 0; j < n; ++j) {
    q[j] = from[j].position_rad;
    zero[j] = 0.0;
    unit[j] = 0.0;
    m[j] = JointArray<double>(n);
  }
  arm.gravity({q.begin(), n}, {g.begin(), n});
  for (std::size_t i = 0; i < n; ++i) {
    unit[i] = 1.0;
    arm.inverse_dynamics({q.begin(), n}, {zero.begin(), n}, {unit.begin(), n}, {tau.begin(), n});
    unit[i] = 0.0;
    for (std::size_t j = 0; j < n; ++j) m[j][i] = tau[j] - g[j];
  }
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    spare_nm[i] = max_torque_nm[i] - std::abs(g[i]);
    own[i] = !std::isfinite(max_torque_nm[i]) ? kInfinity : spare_nm[i] > 0.0 ? spare_nm[i] / m[i][i] : 0.0;
    need[i] = 1.5 * std::abs(from[i].velocity_rad_s) / min_duration_s;
  }
  const auto planned = [&](std::size_t i, double s) { return std::min(need[i], s * own[i]); };
  // Rows a joint cannot hold at all (spare ≤ 0) bound nothing: that joint gets the smallest figure.
  const auto fits = [&](double s) {
    for (std::size_t j = 0; j < n; ++j) {
      if (!std::isfinite(max_torque_nm[j]) || spare_nm[j] <= 0.0) continue;
      double asked_nm = 0.0;
      for (std::size_t i = 0; i < n; ++i) asked_nm += std::abs(m[j][i]) * planned(i, s);
      if (asked_nm > 0.5 * spare_nm[j] * (1.0 + 1e-12)) return false;  // rounding: s = ½ fits a diagonal M
    }
    return true;
  };
  double lo = 0.0, hi = 0.5;  // lo fits (nothing decelerates); the largest s ≤ ½ that fits
  if (fits(hi)) lo = hi;
  for (int k = 0; k < 60 && lo < hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(max_torque_nm[i]))
      out_rad_s2[i] = 0.0;
    else if (spare_nm[i] <= 0.0 || lo * own[i] <= 0.0)
      out_rad_s2[i] = std::numeric_limits<double>::min();
    else
      out_rad_s2[i] = lo * own[i];
  }
}

/// A planned stop, and whether it comes to rest inside the joint's soft limits.
struct PlannedStop {
  StopProfile profile;
  bool inside_limits = true;
};

/// The stop from `from`: min_duration_s long, or longer if max_deceleration_rad_s2 (0: no bound)
/// needs it; shortened, down to what that deceleration allows (and never below shortest_s), when
/// its rest position would lie outside [min_position_rad, max_position_rad]. When even the
/// shortest does (or the joint is outside already), the longest, with inside_limits false.
inline PlannedStop plan_stop(const TrajectorySample& from, double min_duration_s, double shortest_s,
                             double max_deceleration_rad_s2, const JointLimits& limits) noexcept {
  const auto inside = [&](double duration_s) {
    const double rest_rad = StopProfile(from, duration_s).rest_position_rad();
    return rest_rad >= limits.min_position_rad && rest_rad <= limits.max_position_rad;
  };
  const double longest_s =
      StopProfile::duration_for(from, std::max(min_duration_s, shortest_s), max_deceleration_rad_s2);
  if (inside(longest_s)) return {StopProfile(from, longest_s), true};
  double lo_s = StopProfile::duration_for(from, shortest_s, max_deceleration_rad_s2);  // inside, if any is
  if (!inside(lo_s)) return {StopProfile(from, longest_s), false};
  double hi_s = longest_s;  // outside
  for (int i = 0; i < 40; ++i) {
    const double mid_s = 0.5 * (lo_s + hi_s);
    (inside(mid_s) ? lo_s : hi_s) = mid_s;
  }
  return {StopProfile(from, lo_s), true};
}

}  // namespace jointd
