#include "model/lockstep_plant.hpp"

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
      v_(initial.size()),
      a1_(initial.size()),
      a2_(initial.size()),
      a3_(initial.size()),
      a4_(initial.size()),
      v2_(initial.size()),
      v3_(initial.size()),
      v4_(initial.size()) {}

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
  // integrate_rk4() (model/pendulum.hpp) on the whole arm: the same operations per joint.
  const std::size_t n = state_.size();
  const double h = period_s_ / substeps_;
  for (int i = 0; i < substeps_; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      q_[j] = state_[j].position_rad;
      v_[j] = state_[j].velocity_rad_s;
    }
    arm_->forward_dynamics(q_, v_, torque_nm, a1_);
    for (std::size_t j = 0; j < n; ++j) {
      q_[j] = state_[j].position_rad + 0.5 * h * state_[j].velocity_rad_s;
      v2_[j] = state_[j].velocity_rad_s + 0.5 * h * a1_[j];
    }
    arm_->forward_dynamics(q_, v2_, torque_nm, a2_);
    for (std::size_t j = 0; j < n; ++j) {
      q_[j] = state_[j].position_rad + 0.5 * h * v2_[j];
      v3_[j] = state_[j].velocity_rad_s + 0.5 * h * a2_[j];
    }
    arm_->forward_dynamics(q_, v3_, torque_nm, a3_);
    for (std::size_t j = 0; j < n; ++j) {
      q_[j] = state_[j].position_rad + h * v3_[j];
      v4_[j] = state_[j].velocity_rad_s + h * a3_[j];
    }
    arm_->forward_dynamics(q_, v4_, torque_nm, a4_);
    for (std::size_t j = 0; j < n; ++j) {
      JointState& x = state_[j];
      x.position_rad += h / 6.0 * (x.velocity_rad_s + 2.0 * v2_[j] + 2.0 * v3_[j] + v4_[j]);
      x.velocity_rad_s += h / 6.0 * (a1_[j] + 2.0 * a2_[j] + 2.0 * a3_[j] + a4_[j]);
    }
  }
}

}  // namespace jointd
