#include "hal/simdrive/drive_plant.hpp"

#include <algorithm>

#include "hal/simdrive/arm_plant.hpp"

namespace jointd::simdrive {

DrivePlant::DrivePlant(const PendulumParams& params, JointState initial, PlantClock clock, double period_s,
                       int substeps) noexcept
    : params_(params), state_(initial), clock_(clock), period_s_(period_s), substeps_(substeps) {}

DrivePlant::DrivePlant(ArmPlant& arm, std::size_t joint) noexcept
    : arm_(&arm), joint_(joint), clock_(PlantClock::lockstep), period_s_(1.0), substeps_(1) {}

void DrivePlant::start(Time now) noexcept {
  if (arm_ != nullptr) return arm_->start(joint_, now);
  started_ = true;
  last_update_ = now;
}

void DrivePlant::on_sync(Time now) noexcept {
  if (arm_ != nullptr) return arm_->on_sync(joint_, now);
  advance(period_s_);
  last_update_ = now;
}

void DrivePlant::track() noexcept {
  if (arm_ != nullptr) arm_->track(joint_);
}

void DrivePlant::command() noexcept {
  if (arm_ != nullptr) arm_->command(joint_);
}

JointState DrivePlant::state() const noexcept { return arm_ != nullptr ? arm_->state(joint_) : state_; }

DrivePlant::Time DrivePlant::next_step() const noexcept {
  if (arm_ != nullptr) return arm_->next_step();
  if (!started_) return Time::max();
  return last_update_ + std::chrono::round<Time::duration>(std::chrono::duration<double>(period_s_));
}

void DrivePlant::step() noexcept {
  if (arm_ != nullptr) return arm_->step();
  const Time next = next_step();
  if (!at_rest()) advance(period_s_);
  last_update_ = next;
}

void DrivePlant::advance_to_now(Time now) noexcept {
  if (!started_ || arm_ != nullptr) return;  // an arm runs in lockstep only
  advance_to(now);
  last_update_ = std::max(last_update_, now);
}

bool DrivePlant::at_rest() const noexcept {
  if (arm_ != nullptr) return arm_->at_rest();
  return state_.velocity_rad_s == 0.0 && acceleration_rad_s2(params_, state_, torque_nm_) == 0.0;
}

void DrivePlant::set_torque(double torque_nm, Time now) noexcept {
  if (arm_ != nullptr) return arm_->set_torque(joint_, torque_nm);
  if (started_ && clock_ == PlantClock::realtime) advance_to_now(now);
  torque_nm_ = torque_nm;
}

void DrivePlant::advance(double dt_s) noexcept {
  // One call for a normal period keeps lockstep identical to LockstepPlant's single RK4 call.
  while (dt_s > 0.0) {
    const double h = std::min(dt_s, period_s_);
    state_ = integrate_rk4(params_, state_, torque_nm_, h, substeps_);
    dt_s -= h;
  }
}

void DrivePlant::advance_to(Time now) noexcept {
  if (now > last_update_) advance(std::chrono::duration<double>(now - last_update_).count());
}

}  // namespace jointd::simdrive
