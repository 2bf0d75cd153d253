#pragma once
// One simulated joint as a torque drive presents it, advanced in lock-step with the control
// loop (no wall clock): the state is sampled at tick boundaries, and the torque commanded at
// tick k acts, held constant, over tick k + delay_ticks (zero-order hold; before that, zero).
// delay_ticks = 0 is the paper's continuous-time assumption; 1 is what a CiA 402 loop has
// (the drive applies a synchronous RPDO at the next SYNC).
//
// Used by the offline simulator and the in-process HAL backend, so both share one delay model.
// After construction every call is noexcept and allocation-free (real-time safe).

#include <array>

#include "model/command_delay.hpp"
#include "model/pendulum.hpp"

namespace jointd {

class LockstepPlant {
 public:
  /// Preconditions (checked by config validation): period_s > 0, substeps ≥ 1,
  /// 0 ≤ delay_ticks ≤ kMaxDelayTicks.
  LockstepPlant(const PendulumParams& params, JointState initial, double period_s, int delay_ticks,
                int substeps) noexcept;

  /// State at the current tick boundary.
  const JointState& state() const noexcept { return state_; }
  /// The torque that acted over the last step (the command of delay_ticks steps before it).
  double applied_torque_nm() const noexcept { return applied_torque_nm_; }

  /// Commands the torque for the current tick, then advances the plant by one period.
  void step(double commanded_torque_nm) noexcept;

 private:
  PendulumParams params_;
  JointState state_;
  double period_s_;
  int delay_ticks_;
  int substeps_;
  std::array<double, kMaxDelayTicks + 1> pending_{};  // ring: commands still to be applied
  int head_ = 0;
  double applied_torque_nm_ = 0.0;
};

}  // namespace jointd
