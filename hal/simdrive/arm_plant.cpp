#include "hal/simdrive/arm_plant.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "model/arm_rk4.hpp"

namespace jointd::simdrive {

ArmPlant::ArmPlant(std::unique_ptr<ArmDynamics> model, const std::vector<double>& initial_rad, double period_s,
                   int substeps)
    : model_(std::move(model)), dof_(model_->dof()), period_s_(period_s), substeps_(substeps) {
  assert(dof_ <= kMaxJoints && initial_rad.size() == dof_);
  std::copy(initial_rad.begin(), initial_rad.end(), q_.begin());
}

void ArmPlant::start(std::size_t joint, Time now) noexcept {
  const std::lock_guard lock(mutex_);
  tracking_[joint] = false;
  started_ = true;
  // The own clock restarts when the last tracking joint stops: until then the SYNCs moved the arm.
  if (std::none_of(tracking_.begin(), tracking_.begin() + static_cast<std::ptrdiff_t>(dof_), [](bool t) { return t; }))
    last_update_ = std::max(last_update_, now);
}

void ArmPlant::track(std::size_t joint) noexcept {
  const std::lock_guard lock(mutex_);
  tracking_[joint] = true;
  synced_[joint] = true;
}

void ArmPlant::on_sync(std::size_t joint, Time now) noexcept {
  const std::lock_guard lock(mutex_);
  if (cycle_complete_ || synced_[joint]) {
    advance();
    synced_ = {};
    cycle_complete_ = false;
  }
  synced_[joint] = true;
  last_update_ = std::max(last_update_, now);
}

void ArmPlant::command(std::size_t joint) noexcept {
  const std::lock_guard lock(mutex_);
  // A set-point that came before this joint's SYNC of the current cycle belongs to the cycle before.
  if (tracking_[joint] && synced_[joint]) cycle_complete_ = true;
}

ArmPlant::Time ArmPlant::next_step_locked() const noexcept {
  const bool any_tracking =
      std::any_of(tracking_.begin(), tracking_.begin() + static_cast<std::ptrdiff_t>(dof_), [](bool t) { return t; });
  if (!started_ || any_tracking) return Time::max();
  return last_update_ + std::chrono::round<Time::duration>(std::chrono::duration<double>(period_s_));
}

ArmPlant::Time ArmPlant::next_step() const noexcept {
  const std::lock_guard lock(mutex_);
  return next_step_locked();
}

void ArmPlant::step() noexcept {
  const std::lock_guard lock(mutex_);
  const Time next = next_step_locked();
  if (next == Time::max()) return;
  if (!at_rest_locked()) advance();
  last_update_ = next;
}

bool ArmPlant::at_rest() const noexcept {
  const std::lock_guard lock(mutex_);
  return at_rest_locked();
}

bool ArmPlant::at_rest_locked() const noexcept {
  if (std::any_of(qd_.begin(), qd_.begin() + static_cast<std::ptrdiff_t>(dof_), [](double v) { return v != 0.0; }))
    return false;
  std::array<double, kMaxJoints> qdd{};
  model_->forward_dynamics({q_.data(), dof_}, {qd_.data(), dof_}, {tau_.data(), dof_}, {qdd.data(), dof_});
  return std::all_of(qdd.begin(), qdd.begin() + static_cast<std::ptrdiff_t>(dof_),
                     [](double a) { return std::abs(a) <= kRestAcceleration_rad_s2; });
}

void ArmPlant::set_torque(std::size_t joint, double torque_nm) noexcept {
  const std::lock_guard lock(mutex_);
  tau_[joint] = torque_nm;
}

JointState ArmPlant::state(std::size_t joint) const noexcept {
  const std::lock_guard lock(mutex_);
  return JointState{q_[joint], qd_[joint]};
}

void ArmPlant::advance() noexcept {
  integrate_arm_rk4(*model_, {q_.data(), dof_}, {qd_.data(), dof_}, {tau_.data(), dof_}, period_s_, substeps_);
}

}  // namespace jointd::simdrive
