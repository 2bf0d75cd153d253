#include "hal/sim/sim_bus.hpp"

#include <cmath>
#include <cstdio>
#include <thread>

#include "util/time_conversion.hpp"

namespace jointd::hal {

namespace {

// A read() after a long time released advances at most this much: the arm is at rest long since.
constexpr std::int64_t kMaxCatchUpPeriods = 600'000;

}  // namespace

SimBus::SimBus(std::vector<SimJointSetup> joints, double period_s, int delay_ticks, int plant_substeps,
               EnableGuard guard)
    : setups_(std::move(joints)),
      period_s_(period_s),
      delay_ticks_(delay_ticks),
      plant_substeps_(plant_substeps),
      guard_(guard) {}

void SimBus::configure() {
  plants_.clear();
  plants_.reserve(setups_.size());
  for (const SimJointSetup& s : setups_)
    plants_.emplace_back(s.plant, JointState{s.initial_position_rad, 0.0}, period_s_, delay_ticks_, plant_substeps_);
  released_ = false;
}

void SimBus::release() noexcept {
  if (released_) return;
  released_ = true;
  advanced_to_ = Clock::now();
}

void SimBus::step_all(const JointArray<double>* torque_nm) noexcept {
  for (std::size_t j = 0; j < plants_.size(); ++j) plants_[j].step(torque_nm ? (*torque_nm)[j] : 0.0);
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
      for (std::size_t j = 1; j < plants_.size(); ++j)
        if (std::abs(plants_[j].state().velocity_rad_s) > std::abs(plants_[fastest].state().velocity_rad_s)) fastest = j;
      const double v = plants_.empty() ? 0.0 : plants_[fastest].state().velocity_rad_s;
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
  for (std::size_t j = 0; j < plants_.size(); ++j)
    feedback[j] = {plants_[j].state(), plants_[j].applied_torque_nm(), true};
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
