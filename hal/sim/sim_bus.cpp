#include "hal/sim/sim_bus.hpp"

namespace jointd::hal {

SimBus::SimBus(std::vector<SimJointSetup> joints, double period_s, int delay_ticks, int plant_substeps)
    : setups_(std::move(joints)), period_s_(period_s), delay_ticks_(delay_ticks), plant_substeps_(plant_substeps) {}

void SimBus::configure() {
  plants_.clear();
  plants_.reserve(setups_.size());
  for (const SimJointSetup& s : setups_)
    plants_.emplace_back(s.plant, JointState{s.initial_position_rad, 0.0}, period_s_, delay_ticks_, plant_substeps_);
}

IoStatus SimBus::read(Clock::time_point, JointArray<JointFeedback>& feedback) noexcept {
  for (std::size_t j = 0; j < plants_.size(); ++j)
    feedback[j] = {plants_[j].state(), plants_[j].applied_torque_nm(), true};
  return IoStatus::ok;
}

IoStatus SimBus::write(const JointArray<double>& torque_nm) noexcept {
  for (std::size_t j = 0; j < plants_.size(); ++j) plants_[j].step(halted_ ? 0.0 : torque_nm[j]);
  return IoStatus::ok;
}

}  // namespace jointd::hal
