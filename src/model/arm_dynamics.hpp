#pragma once
// The rigid-body dynamics of the whole arm, one interface for every user of the model:
//
//   M(q)·q̈ + C(q, q̇)·q̇ + g(q) + friction(q̇) = τ
//
// The feedforward tables and the torque checks call inverse_dynamics(), the hold and the
// controlled stop gravity(), the plants forward_dynamics(). Two implementations:
//   PendulumArm (model/pendulum_arm.hpp)  every joint the paper's independent pendulum (eq. 1):
//                                         M = diag(I), C = 0, g_j = mgl_e·sin q_j, friction b·q̇;
//   UrdfArm     (model/urdf_arm.hpp)      a serial chain from a URDF, through Orocos KDL.
// Vectors are in chain order, one entry per driven joint (size dof()). Every method is
// noexcept and allocation-free (workspaces are sized at construction) but not thread-safe:
// each thread works on its own clone().

#include <cstddef>
#include <memory>
#include <span>

namespace jointd {

class ArmDynamics {
 public:
  virtual ~ArmDynamics() = default;

  virtual std::size_t dof() const noexcept = 0;
  /// τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) + friction(q̇): the torque that produces q̈ at (q, q̇).
  virtual void inverse_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> qdd,
                                std::span<double> tau) noexcept = 0;
  /// g(q): the torque that holds the arm at rest at q.
  virtual void gravity(std::span<const double> q, std::span<double> g) noexcept = 0;
  /// q̈ = M(q)⁻¹·(τ − C(q, q̇)·q̇ − g(q) − friction(q̇)).
  virtual void forward_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> tau,
                                std::span<double> qdd) noexcept = 0;
  /// An independent copy with its own workspace.
  virtual std::unique_ptr<ArmDynamics> clone() const = 0;
};

}  // namespace jointd
