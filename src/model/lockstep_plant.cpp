#include "model/lockstep_plant.hpp"

#include <stdexcept>
#include <string>

#include "model/arm_rk4.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum_arm.hpp"

namespace jointd {

namespace {
constexpr int kSlots = kMaxDelayTicks + 1;
}  // namespace

LockstepPlant::LockstepPlant(const ArmDynamics& arm, const std::vector<JointState>& initial, double period_s,
                             int delay_ticks, int substeps)
    : arm_(arm.clone()),
      state_(initial),
      period_s_(period_s),
      delay_ticks_(delay_ticks),
      substeps_(substeps),
      pending_nm_(static_cast<std::size_t>(kSlots) * initial.size(), 0.0),
      applied_nm_(initial.size(), 0.0),
      q_(initial.size()),
      v_(initial.size()) {
  if (initial.size() != arm_->dof() || initial.size() > kMaxJoints)
    throw std::invalid_argument("lock-step plant of " + std::to_string(arm_->dof()) + " joints given " +
                                std::to_string(initial.size()) + " initial states; allowed: one per joint, at most " +
                                std::to_string(kMaxJoints));
}

LockstepPlant::LockstepPlant(const PendulumParams& params, JointState initial, double period_s, int delay_ticks,
                             int substeps)
    : LockstepPlant(PendulumArm({params}), {initial}, period_s, delay_ticks, substeps) {}

void LockstepPlant::step(std::span<const double> commanded_torque_nm) noexcept {
  const std::size_t n = state_.size();
  // The slot delay_ticks ahead of head_ is applied delay_ticks steps from now.
  double* ahead = &pending_nm_[static_cast<std::size_t>((head_ + delay_ticks_) % kSlots) * n];
  for (std::size_t j = 0; j < n; ++j) ahead[j] = commanded_torque_nm[j];
  double* now = &pending_nm_[static_cast<std::size_t>(head_) * n];
  for (std::size_t j = 0; j < n; ++j) {
    applied_nm_[j] = now[j];
    now[j] = 0.0;
  }
  integrate(applied_nm_);
  head_ = (head_ + 1) % kSlots;
}

void LockstepPlant::integrate(std::span<const double> torque_nm) noexcept {
  const std::size_t n = state_.size();
  for (std::size_t j = 0; j < n; ++j) {
    q_[j] = state_[j].position_rad;
    v_[j] = state_[j].velocity_rad_s;
  }
  integrate_arm_rk4(*arm_, q_, v_, torque_nm, period_s_, substeps_);
  for (std::size_t j = 0; j < n; ++j) state_[j] = {q_[j], v_[j]};
}

}  // namespace jointd
