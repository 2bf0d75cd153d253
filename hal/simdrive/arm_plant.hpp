#pragma once
// One coupled arm behind several simulated drives, one joint per drive (config key `arm:`):
// M(q)·q̈ + C(q, q̇)·q̇ + g(q) + friction(q̇) = τ through ArmDynamics, integrated with RK4
// (model/arm_rk4.hpp), every joint's torque the one its drive applies (zero while it is not in
// operation enabled: the arm falls, and drags the driven joints with it).
//
// One time for the whole arm (lockstep mode; drive_plant.hpp has a single drive's version):
//   SYNC-driven  while any joint's drive is tracking (operation enabled), the SYNCs advance the
//                arm by one period per cycle: the first SYNC of a cycle on any bus steps it, with
//                every joint's torque held so far; the same cycle's SYNCs on the other buses (the
//                master sends them back to back, docs/design.md) find it stepped. A cycle is
//                counted per joint: a drive that starts tracking joins at the arm's current cycle.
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
  std::array<std::uint64_t, kMaxJoints> cycles_{};  // SYNC cycles each tracking joint has seen
  std::uint64_t steps_ = 0;                         // SYNC cycles the arm has advanced
  bool started_ = false;
  Time last_update_{};
};

}  // namespace jointd::simdrive
