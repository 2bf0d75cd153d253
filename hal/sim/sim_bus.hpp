#pragma once
// The in-process simulated plant: one LockstepPlant over all joints (the coupled arm, or each
// joint the pendulum of eq. 1; the same zero-order hold and command delay as the offline simulator). Lock-step while
// enabled: write() advances every joint by exactly one control period, whatever the wall clock does, so a jointd run
// reproduces jointsim's numbers exactly. read() never waits.
//
// Halted or disabled, the arm is not held: halt() (quick stop and disable alike: the simulated
// drive takes the torque off, it does not brake) and deactivate() release it, and from then on the
// plant runs on the wall clock with zero torque — gravity and damping act, a released arm falls
// and swings as a real one does. Each read() (the loop's monitor(), status) and write() while
// released first advances it by the whole control periods elapsed since. Before the first
// activate() the arm rests at its initial position (as on a brake), so the first run starts there.
//
// activate() applies the EnableGuard (hal/joint_bus.hpp): with the arm released it waits, reading
// the plant every period, for every |θ̇| ≤ max_velocity_rad_s, and throws EnableRefused naming the
// joint and its velocity if one is still faster after `wait`.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/joint_bus.hpp"
#include "model/lockstep_plant.hpp"

namespace jointd::hal {

struct SimJointSetup {
  PendulumParams plant;               ///< without an arm model: the joint's pendulum
  double initial_position_rad = 0.0;  ///< the arm starts at rest here
  std::string name{};                 ///< for EnableRefused's message (empty: the joint's index)
};

class SimBus final : public JointBus {
 public:
  /// `arm`: the simulated arm's dynamics, joints in the order of `joints`; null: every joint its
  /// SimJointSetup::plant pendulum.
  SimBus(std::vector<SimJointSetup> joints, double period_s, int delay_ticks, int plant_substeps,
         EnableGuard guard = {}, std::shared_ptr<const ArmDynamics> arm = {});

  std::size_t joint_count() const noexcept override { return setups_.size(); }
  void configure() override;
  void activate() override;
  void deactivate() noexcept override { release(); }

  IoStatus read(Clock::time_point feedback_deadline, JointArray<JointFeedback>& feedback) noexcept override;
  IoStatus write(const JointArray<double>& torque_nm) noexcept override;
  void halt(DriveStop) noexcept override { release(); }
  IoFault io_fault() const noexcept override { return {}; }  // never not ok

 private:
  void release() noexcept;
  /// Released: advances every joint, torque off, to the wall clock's now.
  void catch_up() noexcept;
  void step_all(const JointArray<double>* torque_nm) noexcept;

  std::vector<SimJointSetup> setups_;
  double period_s_;
  int delay_ticks_;
  int plant_substeps_;
  EnableGuard guard_;
  std::shared_ptr<const ArmDynamics> arm_;
  bool released_ = false;
  Clock::time_point advanced_to_{};     // released: the wall-clock time the plants have reached
  std::optional<LockstepPlant> plant_;  // built by configure()
  JointArray<double> zero_nm_;          // the torque of a released arm
};

}  // namespace jointd::hal
