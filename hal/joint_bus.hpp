#pragma once
// The joint-bus interface: everything the control loop knows about the hardware.
//
// Lifecycle (not real-time; may allocate, block and throw std::runtime_error with a message a
// user can act on):  configure() → activate() → [read/write every tick] → deactivate().
// Per tick (real-time: noexcept, no allocation, no locks, no logging; only the backend's own I/O):
//   read(deadline, feedback)  starts the tick's cycle and waits for its feedback until deadline;
//   write(torques)            sends the tick's torque commands;
//   halt(stop)                the drives' own stop, sent at once: the loop's reaction to a fault
//                             (or the end of a controlled stop); write() sends no torque after it;
//   io_fault()                after a read or write that was not ok, which fault it was;
//   drive_states(out)         each joint's drive as of the last read (none for a plant without drives).
// Trouble in a tick is a status value, never an exception. deactivate() is safe in any state: it
// confirms the halt (or, if none was sent, disables the drives) and leaves them safe.

#include <chrono>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string_view>

#include "hal/drive_state.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum.hpp"
#include "safety/fault.hpp"
#include "util/monotonic_clock.hpp"

namespace jointd::hal {

using Clock = MonotonicClock;  // the loop's clock

/// The worst thing that happened in one read or write.
enum class IoStatus : std::uint8_t {
  ok = 0,
  feedback_late,  ///< some joint's feedback did not arrive before the deadline
  send_failed,    ///< a frame could not be queued (tx queue full)
  bus_error,      ///< the bus reported an error (bus-off, error-passive, overflow)
  drive_fault,  ///< a drive reports a fault or left its operational state, or is lost (its feedback missing beyond the
                ///< backend's bound)
};

std::string_view to_string(IoStatus status) noexcept;

/// How the drives stop when told to halt (CiA 402 controlword).
enum class DriveStop : std::uint8_t {
  quick_stop,  ///< 0x02: the drive brakes on its quick-stop ramp, then disables
  disable,     ///< 0x00 (disable voltage): torque off at once
};

/// The precise fault behind a status that was not ok.
struct IoFault {
  FaultKind kind = FaultKind::feedback_lost;
  std::uint32_t joint = 0;  ///< the joint (drive) it concerns; 0 for the bus as a whole
};

/// Nothing enables a moving joint (docs/faults.md, "Enabling"). Before activate() enables the
/// drives (at start-up, after a fault reset, on an automatic retry) it measures every joint's
/// velocity with the drives still disabled (a released arm falls: the plant keeps moving) and
/// waits up to `wait` for every |θ̇| ≤ max_velocity_rad_s; if one is still faster then, it throws
/// hal::EnableRefused naming the joint and its velocity, and enables nothing. A
/// max_velocity_rad_s of 0 or less turns the check off.
struct EnableGuard {
  double max_velocity_rad_s = 0.05;                        ///< faults.max_enable_velocity_rad_s
  std::chrono::nanoseconds wait{std::chrono::seconds(2)};  ///< faults.max_enable_wait_s
};

/// activate() refused to enable a joint that is still moving (EnableGuard).
class EnableRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One joint's measured state for the current tick.
struct JointFeedback {
  JointState state;
  double torque_nm = 0.0;  ///< torque the drive reports applying (the commanded one in simulation)
  bool fresh = false;      ///< false when this tick's feedback was late: state is the last known
};

class JointBus {
 public:
  virtual ~JointBus() = default;
  JointBus() = default;
  JointBus(const JointBus&) = delete;
  JointBus& operator=(const JointBus&) = delete;

  virtual std::size_t joint_count() const noexcept = 0;
  virtual void configure() = 0;
  virtual void activate() = 0;
  virtual void deactivate() noexcept = 0;

  virtual IoStatus read(Clock::time_point feedback_deadline, JointArray<JointFeedback>& feedback) noexcept = 0;
  virtual IoStatus write(const JointArray<double>& torque_nm) noexcept = 0;
  virtual void halt(DriveStop stop) noexcept = 0;
  virtual IoFault io_fault() const noexcept = 0;
  /// Fills out[j] (out has joint_count() entries) for each joint j whose drive the backend knows;
  /// leaves out as it is otherwise. Real-time: noexcept, allocation-free.
  virtual void drive_states(std::span<DriveState> out) const noexcept { (void)out; }
};

}  // namespace jointd::hal
