#include "model/lockstep_plant.hpp"

namespace jointd {

LockstepPlant::LockstepPlant(const PendulumParams& params, JointState initial, double period_s,
                             int delay_ticks, int substeps) noexcept
    : params_(params), state_(initial), period_s_(period_s), delay_ticks_(delay_ticks), substeps_(substeps) {}

void LockstepPlant::step(double commanded_torque_nm) noexcept {
  constexpr int kSlots = kMaxDelayTicks + 1;
  // The slot delay_ticks ahead of head_ is applied delay_ticks steps from now.
  pending_[(head_ + delay_ticks_) % kSlots] = commanded_torque_nm;
  applied_torque_nm_ = pending_[head_];
  state_ = integrate_rk4(params_, state_, applied_torque_nm_, period_s_, substeps_);
  pending_[head_] = 0.0;
  head_ = (head_ + 1) % kSlots;
}

}  // namespace jointd
