#pragma once
// The simulated arm as torque drives present it, advanced in lock-step with the control loop (no
// wall clock): the state is sampled at tick boundaries, and the torque commanded at tick k acts,
// held constant, over tick k + delay_ticks on every joint (zero-order hold; before that, zero).
// delay_ticks = 0 is the paper's continuous-time assumption; 1 is what a CiA 402 loop has (the
// drive applies a synchronous RPDO at the next SYNC).
//
// One coupled plant over all joints: integrate_arm_rk4() (model/arm_rk4.hpp), classical RK4 on
// the arm's forward dynamics, `substeps` steps per period. For a PendulumArm every joint's
// arithmetic is integrate_rk4()'s (model/pendulum.hpp), operation for operation, so its numbers
// are those of each joint integrated on its own.
//
// Used by the offline simulator and the in-process HAL backend, so both share one delay model.
// After construction every call is noexcept and allocation-free (real-time safe).

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "model/arm_dynamics.hpp"
#include "model/command_delay.hpp"
#include "model/pendulum.hpp"

namespace jointd {

class LockstepPlant {
 public:
  /// Preconditions (checked by config validation): period_s > 0, substeps ≥ 1,
  /// 0 ≤ delay_ticks ≤ kMaxDelayTicks. Throws std::invalid_argument unless initial.size() ==
  /// arm.dof() ≤ kMaxJoints. Works on its own clone of arm.
  LockstepPlant(const ArmDynamics& arm, const std::vector<JointState>& initial, double period_s, int delay_ticks,
                int substeps);
  /// A single joint, the paper's pendulum.
  LockstepPlant(const PendulumParams& params, JointState initial, double period_s, int delay_ticks, int substeps);

  std::size_t dof() const noexcept { return state_.size(); }
  /// Joint j's state at the current tick boundary.
  const JointState& state(std::size_t j = 0) const noexcept { return state_[j]; }
  /// The torque that acted on joint j over the last step (the command of delay_ticks steps before it).
  double applied_torque_nm(std::size_t j = 0) const noexcept { return applied_nm_[j]; }

  /// Commands every joint's torque for the current tick (size dof()), then advances the arm by one period.
  void step(std::span<const double> commanded_torque_nm) noexcept;
  /// step() of a single-joint plant.
  void step(double commanded_torque_nm) noexcept { step(std::span<const double>(&commanded_torque_nm, 1)); }

 private:
  void integrate(std::span<const double> torque_nm) noexcept;

  std::unique_ptr<ArmDynamics> arm_;
  std::vector<JointState> state_;
  double period_s_;
  int delay_ticks_;
  int substeps_;
  std::vector<double> pending_nm_;  // ring of (kMaxDelayTicks + 1) × dof: commands still to be applied
  int head_ = 0;
  std::vector<double> applied_nm_;
  std::vector<double> q_, v_;  // the state as integrate_arm_rk4 takes it
};

}  // namespace jointd
