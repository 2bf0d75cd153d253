#pragma once
// The pendulum behind the simulated drive (src/model/pendulum.hpp, integrated with RK4), with the
// drive's two notions of time:
//
//   lockstep   each SYNC advances the plant by exactly period_s, whatever the wall clock, so a
//              run is deterministic. Between SYNCs the plant does not move: a torque change
//              between SYNC k and k+1 acts over the whole period that ends at SYNC k+1.
//   realtime   each SYNC advances the plant by the measured time since the previous one, and a
//              torque change first advances it to the moment of the change.
//
// Either way the plant stands still until the first SYNC (the master's SYNC starts the
// experiment) and the torque is held constant between updates (zero-order hold). In lockstep the
// result equals LockstepPlant(delay 0) bit for bit. After construction noexcept and
// allocation-free (real-time safe).

#include <chrono>

#include "util/monotonic_clock.hpp"
#include <cstdint>

#include "model/pendulum.hpp"

namespace jointd::simdrive {

enum class PlantClock : std::uint8_t { lockstep, realtime };

class DrivePlant {
 public:
  using Time = MonotonicClock::time_point;

  /// Preconditions (config validation): period_s > 0, substeps ≥ 1. In realtime mode a long gap
  /// is integrated in chunks of at most period_s with `substeps` RK4 steps each.
  DrivePlant(const PendulumParams& params, JointState initial, PlantClock clock, double period_s,
             int substeps) noexcept;

  /// The plant's part of a SYNC: advance to the SYNC's time with the torque held so far.
  void on_sync(Time now) noexcept;
  /// From now on the motor produces torque_nm (realtime: after advancing to `now`).
  void set_torque(double torque_nm, Time now) noexcept;

  const JointState& state() const noexcept { return state_; }

 private:
  void advance(double dt_s) noexcept;
  void advance_to(Time now) noexcept;  // realtime, once started: from last_update_ to now

  PendulumParams params_;
  JointState state_;
  PlantClock clock_;
  double period_s_;
  int substeps_;
  double torque_nm_ = 0.0;
  bool started_ = false;  // a SYNC has been seen
  Time last_update_{};    // realtime: the time the state belongs to
};

}  // namespace jointd::simdrive
