#include "hal/sim/sim_bus.hpp"

#include <cmath>
#include <cstdio>
#include <thread>

#include "model/pendulum_arm.hpp"
#include "util/time_conversion.hpp"

namespace jointd::hal {

namespace {

// A read() after a long time released advances at most this much: the arm is at rest long since.
constexpr std::int64_t kMaxCatchUpPeriods = 600'000;

}  // namespace

SimBus::SimBus(std::vector<SimJointSetup> joints, double period_s, int delay_ticks, int plant_substeps,
               EnableGuard guard, std::shared_ptr<const ArmDynamics> arm)
    : setups_(std::move(joints)),
      period_s_(period_s),
      delay_ticks_(delay_ticks),
      plant_substeps_(plant_substeps),
      guard_(guard),
      arm_(std::move(arm)),
      zero_nm_(setups_.size()) {}

void SimBus::configure() {
  std::vector<JointState> initial;
  std::vector<PendulumParams> pendulums;
  for (const SimJointSetup& s : setups_) {
    initial.push_back({s.initial_position_rad, 0.0});
    pendulums.push_back(s.plant);
  }
  plant_.emplace(arm_ ? *arm_ : static_cast<const ArmDynamics&>(PendulumArm(std::move(pendulums))), initial, period_s_,
                 delay_ticks_, plant_substeps_);
  released_ = false;
}

void SimBus::release() noexcept {
  if (released_) return;
  released_ = true;
  advanced_to_ = Clock::now();
}

void SimBus::step_all(const JointArray<double>* torque_nm) noexcept {
  const JointArray<double>& u = torque_nm ? *torque_nm : zero_nm_;
  plant_->step(std::span<const double>(u.begin(), setups_.size()));
}

void SimBus::catch_up() noexcept {
  if (!released_) return;
  const auto period = seconds_to_ns(period_s_);
  const Clock::time_point now = Clock::now();
  if (now <= advanced_to_) return;
  const std::int64_t periods = (now - advanced_to_) / period;
  for (std::int64_t i = 0; i < std::min(periods, kMaxCatchUpPeriods); ++i) step_all(nullptr);
  advanced_to_ += periods * period;
}

void SimBus::activate() {
  if (released_ && guard_.max_velocity_rad_s > 0.0) {
    const Clock::time_point give_up = Clock::now() + guard_.wait;
    const auto period = seconds_to_ns(period_s_);
    while (true) {
      catch_up();
      std::size_t fastest = 0;
      for (std::size_t j = 1; j < plant_->dof(); ++j)
        if (std::abs(plant_->state(j).velocity_rad_s) > std::abs(plant_->state(fastest).velocity_rad_s)) fastest = j;
      const double v = plant_->dof() == 0 ? 0.0 : plant_->state(fastest).velocity_rad_s;
      if (std::abs(v) <= guard_.max_velocity_rad_s) break;
      if (Clock::now() >= give_up) {
        const std::string name = setups_[fastest].name.empty() ? std::to_string(fastest) : setups_[fastest].name;
        char text[256];
        std::snprintf(text, sizeof text,
                      "joint %s is still moving at %.3f rad/s after waiting %.1f s for it to come to rest "
                      "(faults.max_enable_velocity_rad_s %.3f): not enabling a moving joint",
                      name.c_str(), v, std::chrono::duration<double>(guard_.wait).count(), guard_.max_velocity_rad_s);
        throw EnableRefused(text);
      }
      std::this_thread::sleep_for(period);
    }
  }
  released_ = false;  // lock-step from here: the loop's writes advance the plants
}

IoStatus SimBus::read(Clock::time_point, JointArray<JointFeedback>& feedback) noexcept {
  catch_up();
  for (std::size_t j = 0; j < plant_->dof(); ++j) feedback[j] = {plant_->state(j), plant_->applied_torque_nm(j), true};
  return IoStatus::ok;
}

IoStatus SimBus::write(const JointArray<double>& torque_nm) noexcept {
  if (!released_) {
    step_all(&torque_nm);
    return IoStatus::ok;
  }
  catch_up();  // released: the torque is off; a write is one more period of the fall
  step_all(nullptr);
  advanced_to_ += seconds_to_ns(period_s_);
  return IoStatus::ok;
}

}  // namespace jointd::hal
