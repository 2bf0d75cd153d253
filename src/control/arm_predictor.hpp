#pragma once
// The delay-compensating controller's state predictor, for the whole arm (a Smith-predictor-style
// state predictor). The torque computed at tick k acts over [t_{k+d}, t_{k+d+1})
// (trajectory_table.hpp), so the feedback of tick k acts on the state at t_{k+d}: the measured
// state of every joint at t_k integrated with the controller's ArmDynamics (RK4,
// kSubsteps steps per period, model/arm_rk4.hpp) over the d torque vectors already sent and not
// yet applied, oldest first. The joints are coupled: each joint's prediction feels the others'
// inertia, Coriolis and gravity torques, and the others' torques in flight.
//
// Without an arm model the ArmDynamics is a PendulumArm of the joints' models, and each joint's
// prediction is integrate_rk4() of its own pendulum (model/pendulum.hpp), operation for operation.
//
// The caller reports the torques actually sent each tick (after the limits) through sent(); a
// tick that sent nothing reports nothing. Construction clones the model (allocates); every other
// method is noexcept, allocation-free and bounded in time (real-time safe). Not thread-safe.

#include <array>
#include <cstddef>
#include <memory>
#include <span>

#include "model/arm_dynamics.hpp"
#include "model/command_delay.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum.hpp"

namespace jointd {

class ArmPredictor {
 public:
  /// RK4 steps per period: the prediction's error is ~1e-15 rad at 1 ms on the paper's arm.
  static constexpr int kSubsteps = 4;

  /// Predicts over delay_ticks ticks of period_s with its own clone of `model` (0 ticks: the
  /// prediction is the measured state). Throws std::invalid_argument unless
  /// 0 ≤ delay_ticks ≤ kMaxDelayTicks, period_s > 0 and model.dof() ≤ kMaxJoints.
  ArmPredictor(const ArmDynamics& model, int delay_ticks, double period_s);

  std::size_t dof() const noexcept { return dof_; }
  int delay_ticks() const noexcept { return delay_ticks_; }

  /// predicted[j]: joint j's state at t_{k+d}, from every joint's measured state at t_k (both of
  /// size dof()).
  void predict(std::span<const JointState> measured, std::span<JointState> predicted) noexcept;
  /// The torques sent this tick (size dof()): the newest in flight; the oldest has begun to act.
  void sent(std::span<const double> torque_nm) noexcept;
  /// Nothing in flight: a new run after the drives were halted.
  void clear() noexcept;

 private:
  std::unique_ptr<ArmDynamics> model_;
  std::size_t dof_;
  int delay_ticks_;
  double period_s_;
  std::array<JointArray<double>, kMaxDelayTicks> sent_nm_{};  // the last d sent, oldest at head_
  int head_ = 0;
};

}  // namespace jointd
