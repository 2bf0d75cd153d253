#include "model/pendulum.hpp"

#include <cmath>

namespace jointd {

double acceleration_rad_s2(const PendulumParams& p, const JointState& x, double torque_nm) noexcept {
  return (torque_nm - p.damping_nms * x.velocity_rad_s - p.gravity_torque_nm * std::sin(x.position_rad)) /
         p.inertia_kgm2;
}

double inverse_dynamics_nm(const PendulumParams& p, double position_rad, double velocity_rad_s,
                           double acceleration_rad_s2) noexcept {
  return p.inertia_kgm2 * acceleration_rad_s2 + p.damping_nms * velocity_rad_s +
         p.gravity_torque_nm * std::sin(position_rad);
}

double mean_inverse_dynamics_nm(const PendulumParams& p, double position_change_rad, double velocity_change_rad_s,
                                double mean_sin_position, double interval_s) noexcept {
  return (p.inertia_kgm2 * velocity_change_rad_s + p.damping_nms * position_change_rad) / interval_s +
         p.gravity_torque_nm * mean_sin_position;
}

JointState integrate_rk4(const PendulumParams& p, JointState x, double torque_nm, double dt_s, int substeps) noexcept {
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) {
    const double v1 = x.velocity_rad_s;
    const double a1 = acceleration_rad_s2(p, x, torque_nm);
    const JointState x2{x.position_rad + 0.5 * h * v1, x.velocity_rad_s + 0.5 * h * a1};
    const double a2 = acceleration_rad_s2(p, x2, torque_nm);
    const JointState x3{x.position_rad + 0.5 * h * x2.velocity_rad_s, x.velocity_rad_s + 0.5 * h * a2};
    const double a3 = acceleration_rad_s2(p, x3, torque_nm);
    const JointState x4{x.position_rad + h * x3.velocity_rad_s, x.velocity_rad_s + h * a3};
    const double a4 = acceleration_rad_s2(p, x4, torque_nm);
    x.position_rad += h / 6.0 * (v1 + 2.0 * x2.velocity_rad_s + 2.0 * x3.velocity_rad_s + x4.velocity_rad_s);
    x.velocity_rad_s += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }
  return x;
}

}  // namespace jointd
