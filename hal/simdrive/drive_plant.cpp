#include "hal/simdrive/drive_plant.hpp"

#include <algorithm>

namespace jointd::simdrive {

DrivePlant::DrivePlant(const PendulumParams& params, JointState initial, PlantClock clock,
                       double period_s, int substeps) noexcept
    : params_(params), state_(initial), clock_(clock), period_s_(period_s), substeps_(substeps) {}

void DrivePlant::start(Time now) noexcept {
  started_ = true;
  last_update_ = now;
}

void DrivePlant::on_sync(Time now) noexcept {
  advance(period_s_);
  last_update_ = now;
}

DrivePlant::Time DrivePlant::next_step() const noexcept {
  if (!started_) return Time::max();
  return last_update_ + std::chrono::round<Time::duration>(
                            std::chrono::duration<double>(period_s_));
}

void DrivePlant::step() noexcept {
  const Time next = next_step();
  if (!at_rest()) advance(period_s_);
  last_update_ = next;
}

void DrivePlant::advance_to_now(Time now) noexcept {
  if (!started_) return;
  advance_to(now);
  last_update_ = std::max(last_update_, now);
}

bool DrivePlant::at_rest() const noexcept {
  return state_.velocity_rad_s == 0.0 && acceleration_rad_s2(params_, state_, torque_nm_) == 0.0;
}

void DrivePlant::set_torque(double torque_nm, Time now) noexcept {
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
