#pragma once
// The paper's eq. 1 written linear in its parameters, for identification and adaptation:
//   u = I·θ̈ + b·θ̇ + mgl_e·sin θ = φᵀ·p,   φ = [θ̈, θ̇, sin θ],   p = [I, b, mgl_e]
//
// Measured data give θ and θ̇ at the control ticks and the torque held over each period, but no
// θ̈. Rather than differentiate θ̇ (which amplifies noise), the equation is integrated over a
// window of W periods [t_a, t_a + W·Δt] and divided by its length — the same box filter applied
// to both sides, which keeps the equation exact:
//   θ̈ → (θ̇(t_a+WΔt) − θ̇(t_a)) / (WΔt)          exact
//   θ̇ → (θ(t_a+WΔt) − θ(t_a)) / (WΔt)            exact
//   sin θ → mean over the W periods of (sin θ_m + sin θ_{m+1})/2   trapezoid, O(Δt²)
//   u → mean of the torques that acted over the W periods        exact under zero-order hold
// Noise on θ̇ enters the θ̈ column divided by WΔt, not Δt.
//
// Header-only, noexcept, allocation-free: real-time safe.

#include <Eigen/Core>
#include <cmath>

#include "model/pendulum.hpp"

namespace jointd {

using PendulumVector = Eigen::Vector3d;  ///< [inertia_kgm2, damping_nms, gravity_torque_nm]

inline PendulumVector to_vector(const PendulumParams& p) noexcept {
  return {p.inertia_kgm2, p.damping_nms, p.gravity_torque_nm};
}
inline PendulumParams to_params(const PendulumVector& v) noexcept { return {v[0], v[1], v[2]}; }

/// φ at one instant of a known motion (a desired trajectory sample).
inline PendulumVector pendulum_regressor(double position_rad, double velocity_rad_s,
                                         double acceleration_rad_s2) noexcept {
  return {acceleration_rad_s2, velocity_rad_s, std::sin(position_rad)};
}

/// One row of the window-integrated equation: torque_nm ≈ phiᵀ·p.
struct RegressionRow {
  PendulumVector phi = PendulumVector::Zero();
  double torque_nm = 0.0;
};

/// The row of the window of `window_ticks` periods whose samples are index 0 … window_ticks:
/// position(i), velocity(i) are the state at its ticks and applied_torque(i), i < window_ticks, the
/// torque that acted over period i (the command of delay ticks before it). Callables, so that a
/// ring buffer and a plain array serve alike. Precondition: window_ticks ≥ 1, period_s > 0.
template <typename Position, typename Velocity, typename Torque>
RegressionRow window_row(const Position& position, const Velocity& velocity, const Torque& applied_torque,
                         int window_ticks, double period_s) noexcept {
  const double span_s = window_ticks * period_s;
  double sin_sum = 0.0, torque_sum = 0.0;
  double sin_prev = std::sin(position(0));
  for (int i = 0; i < window_ticks; ++i) {
    const double sin_next = std::sin(position(i + 1));
    sin_sum += 0.5 * (sin_prev + sin_next);
    sin_prev = sin_next;
    torque_sum += applied_torque(i);
  }
  RegressionRow row;
  row.phi = {(velocity(window_ticks) - velocity(0)) / span_s, (position(window_ticks) - position(0)) / span_s,
             sin_sum / window_ticks};
  row.torque_nm = torque_sum / window_ticks;
  return row;
}

}  // namespace jointd
