#pragma once
// The paper's single-joint arm (eq. 1):   I·θ̈ + b·θ̇ + mgl_e·sin θ = u
// One implementation of the equation of motion, used by every plant (offline simulator,
// in-process HAL plant, simulated drive) and by the inverse-dynamics feedforward (eq. 24).
// All functions are pure, noexcept and real-time safe.

namespace jointd {

/// Physical parameters of one joint. Plant and controller model each hold their own set:
/// a controller whose model differs from the plant is the paper's modelling error.
struct PendulumParams {
  double inertia_kgm2 = 1.0;       ///< I, effective moment of inertia about the joint axis
  double damping_nms = 1.0;        ///< b, viscous damping, N·m per rad/s
  double gravity_torque_nm = 1.0;  ///< mgl_e, gravity torque at θ = π/2
};

/// Measured or simulated state of one joint.
struct JointState {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
};

/// θ̈ = (u − b·θ̇ − mgl_e·sin θ) / I
double acceleration_rad_s2(const PendulumParams& p, const JointState& x, double torque_nm) noexcept;

/// Inverse dynamics (eq. 24): the torque that produces acceleration θ̈ at state (θ, θ̇).
double inverse_dynamics_nm(const PendulumParams& p, double position_rad, double velocity_rad_s,
                           double acceleration_rad_s2) noexcept;

/// The mean of the inverse dynamics over an interval of length interval_s along a path that
/// changes θ by position_change_rad and θ̇ by velocity_change_rad_s, with mean_sin_position the
/// mean of sin θ over it: I·Δθ̇/Δt + b·Δθ/Δt + mgl_e·⟨sin θ⟩ (the integrals of θ̈ and θ̇ are exact).
double mean_inverse_dynamics_nm(const PendulumParams& p, double position_change_rad, double velocity_change_rad_s,
                                double mean_sin_position, double interval_s) noexcept;

/// Advances the state by dt_s under a constant torque with `substeps` classical RK4 steps.
JointState integrate_rk4(const PendulumParams& p, JointState x, double torque_nm, double dt_s, int substeps) noexcept;

}  // namespace jointd
