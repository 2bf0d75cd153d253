#pragma once
// The whole arm advanced over one interval under constant joint torques: classical RK4 on
// q̈ = ArmDynamics::forward_dynamics(q, q̇, τ), the same stages and the same arithmetic as the
// single joint's integrate_rk4 (model/pendulum.hpp), so that a PendulumArm gives exactly its
// numbers. noexcept and allocation-free (stage storage on the stack, at most kMaxJoints joints).

#include <span>

#include "model/arm_dynamics.hpp"

namespace jointd {

/// Advances (q, q̇) in place by dt_s under τ with `substeps` RK4 steps. Preconditions:
/// q, qd and tau have model.dof() ≤ kMaxJoints entries, dt_s > 0, substeps ≥ 1.
void integrate_arm_rk4(ArmDynamics& model, std::span<double> q, std::span<double> qd, std::span<const double> tau,
                       double dt_s, int substeps) noexcept;

}  // namespace jointd
