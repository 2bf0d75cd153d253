#pragma once
// The pendulum behind the simulated drive (src/model/pendulum.hpp, integrated with RK4), with the
// drive's notions of time. The plant moves from power-on, as a real load does; what moves it is
// either the master's SYNC or the drive's own clock:
//
//   tracking   (lockstep mode, operation enabled) each SYNC advances the plant by exactly
//              period_s, whatever the wall clock, so a run is deterministic. Between SYNCs the
//              plant does not move: a torque change between SYNC k and k+1 acts over the whole
//              period that ends at SYNC k+1. In this phase the result equals LockstepPlant
//              (delay 0) bit for bit.
//   own clock  (every other state, and realtime mode) the plant advances in steps of period_s
//              from its last update on the drive's own clock (run_own_clock()), with the torque
//              the drive applies (zero, or the quick stop's braking): a released arm falls.
//              In realtime mode a SYNC and a torque change also advance it to their moment.
//
// A plant at rest in an equilibrium (zero velocity and acceleration) stays exactly where it is,
// so a tracking run that starts from rest at the bottom (θ = 0) is as deterministic as before.
// The torque is held constant between updates (zero-order hold). After construction noexcept and
// allocation-free (real-time safe).
//
// Or one joint of a coupled arm (arm_plant.hpp): the same calls, passed on to the arm that every
// drive of the arm shares (lockstep mode only).

#include <chrono>
#include <cstddef>

#include <cstdint>
#include "util/monotonic_clock.hpp"

#include "model/pendulum.hpp"

namespace jointd::simdrive {

class ArmPlant;

enum class PlantClock : std::uint8_t { lockstep, realtime };

class DrivePlant {
 public:
  using Time = MonotonicClock::time_point;

  /// Preconditions (config validation): period_s > 0, substeps ≥ 1. In realtime mode a long gap
  /// is integrated in chunks of at most period_s with `substeps` RK4 steps each.
  DrivePlant(const PendulumParams& params, JointState initial, PlantClock clock, double period_s,
             int substeps) noexcept;
  /// Joint `joint` of `arm` (which outlives this plant).
  DrivePlant(ArmPlant& arm, std::size_t joint) noexcept;

  /// The own clock (re)starts at `now`: at power-on, and when tracking ends (until then the
  /// lockstep plant waited for the next SYNC, so the time since the last one did not pass for it).
  void start(Time now) noexcept;
  /// Tracking: a SYNC advances the plant by one period with the torque held so far.
  void on_sync(Time now) noexcept;
  /// Tracking begins (lockstep, operation enabled): from now on SYNCs move the plant.
  void track() noexcept;
  /// Tracking: the master's set-point for the next cycle came (an arm's cycles, arm_plant.hpp).
  void command() noexcept;
  /// Own clock: the next moment the plant advances, one period after its last update.
  Time next_step() const noexcept;
  /// Own clock: one period on from the last update (call while next_step() <= now).
  void step() noexcept;
  /// Realtime: advance to `now` (a SYNC's moment).
  void advance_to_now(Time now) noexcept;
  /// Zero velocity and acceleration with the torque applied: stepping would change nothing.
  bool at_rest() const noexcept;
  /// From now on the motor produces torque_nm (realtime: after advancing to `now`).
  void set_torque(double torque_nm, Time now) noexcept;

  JointState state() const noexcept;

 private:
  void advance(double dt_s) noexcept;
  void advance_to(Time now) noexcept;  // realtime, once started: from last_update_ to now

  ArmPlant* arm_ = nullptr;  // a joint of this arm, or the pendulum below
  std::size_t joint_ = 0;
  PendulumParams params_;
  JointState state_;
  PlantClock clock_;
  double period_s_;
  int substeps_;
  double torque_nm_ = 0.0;
  bool started_ = false;  // start() was called
  Time last_update_{};    // the time the state belongs to
};

}  // namespace jointd::simdrive
