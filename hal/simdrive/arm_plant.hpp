#pragma once
// One coupled arm behind several simulated drives, one joint per drive (config key `arm:`):
// M(q)·q̈ + C(q, q̇)·q̇ + g(q) + friction(q̇) = τ through ArmDynamics, integrated with RK4
// (model/arm_rk4.hpp), every joint's torque the one its drive applies (zero while it is not in
// operation enabled: the arm falls, and drags the driven joints with it).
//
// One time for the whole arm (lockstep mode; drive_plant.hpp has a single drive's version):
//   SYNC-driven  while any joint's drive is tracking (operation enabled), the SYNCs advance the
//                arm by one period per cycle, with every joint's torque held so far. A cycle is
//                the SYNCs of one master cycle, one on each bus (jointd's, hal/can/cia402_arm.hpp:
//                SYNC on every bus, every drive's TPDOs taken in, then every drive's RPDO). Its
//                first SYNC, on whichever bus, steps the arm; the others find it stepped. Which
//                SYNC is a cycle's first cannot depend on the order in which the buses' threads
//                handle them, so a SYNC starts a new cycle when
//                  - a tracking drive has received its set-point (an RPDO, command()) after its
//                    SYNC of the current cycle: the master sends set-points only once every
//                    drive answered the cycle's SYNC, so every SYNC of the cycle is in; or
//                  - its joint has already had a SYNC in the current cycle (a master that sends
//                    no RPDOs, a bus whose drives stopped answering, the unpaired SYNCs of
//                    buses that are enabled one after the other).
//                Counting SYNCs per joint instead goes wrong once the buses' counts differ (the
//                master's enabling keeps SYNC running on a bus that is enabled before the
//                others): a bus whose count is behind then samples the arm before the cycle's
//                step, and latches its torque before it, whenever its thread comes first.
//                A drive that starts tracking joins the current cycle as having had its SYNC.
//                No SYNC waits for another bus: a drive's TPDOs reach the bus only once its SYNC
//                call has returned, its torque latched (drive_bus.cpp sends what the call
//                returns), and the master sends the next cycle's SYNCs only after every TPDO, so
//                every torque of a cycle is in before the next cycle's step.
//   own clock    while no drive tracks: steps of period_s from the last update on the drives' own
//                clock, whichever drive asks first.
// The drives of several buses run on one thread each (jointd-simdrive, one per interface), so
// every call takes a mutex: the simulated drive is not a real-time program, and a joint's state is
// returned by value. After construction allocation-free.

#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "model/arm_dynamics.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum.hpp"
#include "util/monotonic_clock.hpp"

namespace jointd::simdrive {

class ArmPlant {
 public:
  using Time = MonotonicClock::time_point;
  static constexpr double kRestAcceleration_rad_s2 = 1e-9;

  /// Preconditions (config validation): initial_rad.size() == model->dof() ≤ kMaxJoints,
  /// period_s > 0, substeps ≥ 1. The arm is at rest at initial_rad.
  ArmPlant(std::unique_ptr<ArmDynamics> model, const std::vector<double>& initial_rad, double period_s, int substeps);

  std::size_t dof() const noexcept { return dof_; }

  // A joint's drive's view; the same contract as DrivePlant's methods of the same names.
  void start(std::size_t joint, Time now) noexcept;  ///< power-on, or tracking ends
  void track(std::size_t joint) noexcept;            ///< tracking begins (operation enabled)
  void on_sync(std::size_t joint, Time now) noexcept;
  /// The joint's drive received the master's set-point for the next cycle (tracking: an RPDO).
  void command(std::size_t joint) noexcept;
  Time next_step() const noexcept;
  void step() noexcept;
  /// Zero velocity and |q̈| ≤ kRestAcceleration_rad_s2 in every joint with the torques applied:
  /// an equilibrium as exact as the URDF's numbers give it (g(q) of a hanging arm is about
  /// 1e-15 N·m, not 0), in which the own clock does not step the arm (a period's step would move a
  /// joint by less than 1e-15 rad, and would cost a simulated drive's thread its time).
  bool at_rest() const noexcept;
  void set_torque(std::size_t joint, double torque_nm) noexcept;
  JointState state(std::size_t joint) const noexcept;

 private:
  void advance() noexcept;  // one period, every joint's torque; mutex held
  Time next_step_locked() const noexcept;
  bool at_rest_locked() const noexcept;

  mutable std::mutex mutex_;
  std::unique_ptr<ArmDynamics> model_;
  std::size_t dof_;
  double period_s_;
  int substeps_;
  std::array<double, kMaxJoints> q_{}, qd_{}, tau_{};
  std::array<bool, kMaxJoints> tracking_{};
  std::array<bool, kMaxJoints> synced_{};  // the joint has had its SYNC of the current cycle
  bool cycle_complete_ = false;            // a set-point came after the current cycle's SYNCs
  bool started_ = false;
  Time last_update_{};
};

}  // namespace jointd::simdrive
