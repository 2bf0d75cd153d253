#pragma once
// The in-process simulated plant: each joint a LockstepPlant (the pendulum of eq. 1, the same
// zero-order hold and command delay as the offline simulator). Lock-step: write() advances
// every joint by exactly one control period, whatever the wall clock does, so a jointd run
// reproduces jointsim's numbers exactly. read() never waits. halt() takes the torque off (the
// simulated drive's quick stop and disable are both "torque off"); activate() gives it back.

#include <vector>

#include "hal/joint_bus.hpp"
#include "model/lockstep_plant.hpp"

namespace jointd::hal {

struct SimJointSetup {
  PendulumParams plant;
  double initial_position_rad = 0.0;  ///< the arm starts at rest here
};

class SimBus final : public JointBus {
 public:
  SimBus(std::vector<SimJointSetup> joints, double period_s, int delay_ticks, int plant_substeps);

  std::size_t joint_count() const noexcept override { return setups_.size(); }
  void configure() override;
  void activate() override { halted_ = false; }
  void deactivate() noexcept override {}

  IoStatus read(Clock::time_point feedback_deadline, JointArray<JointFeedback>& feedback) noexcept override;
  IoStatus write(const JointArray<double>& torque_nm) noexcept override;
  void halt(DriveStop) noexcept override { halted_ = true; }
  IoFault io_fault() const noexcept override { return {}; }  // never not ok

 private:
  std::vector<SimJointSetup> setups_;
  double period_s_;
  int delay_ticks_;
  int plant_substeps_;
  bool halted_ = false;
  std::vector<LockstepPlant> plants_;  // built by configure(), never resized after
};

}  // namespace jointd::hal
