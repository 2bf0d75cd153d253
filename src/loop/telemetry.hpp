#pragma once
// What the RT loop reports, as fixed-size records pushed through SPSC rings (no allocation, no
// locks, no logging on the RT thread): one TelemetrySample per tick, and a LoopEvent whenever
// something changes that a person should read in the log.

#include <array>
#include <cstdint>

#include "model/joint_array.hpp"
#include "model/pendulum.hpp"

namespace jointd {

/// Status bits of a tick (TelemetrySample::status).
enum TickStatus : std::uint32_t {
  kTickOverrun = 1u << 0,        ///< the tick woke more than one period late
  kTickFeedbackLate = 1u << 1,   ///< some joint's feedback missed the tick's budget: its last sample is held
  kTickSendFailed = 1u << 2,     ///< a command could not be queued
  kTickBusError = 1u << 3,       ///< the bus reported an error
  kTickDriveFault = 1u << 4,     ///< a drive reports a fault
};

struct TelemetryJoint {
  double desired_rad;
  double position_rad;
  double velocity_rad_s;
  double feedforward_nm;
  double feedback_nm;
  double torque_nm;       ///< u as sent, after the limits
  double command_nm;      ///< u as the controller asked, before the limits
  std::uint8_t limit_flags;  ///< TorqueLimitFlag bits (control/joint_limits.hpp)
  /// 0: the joint's feedforward does not adapt; else 1 + the AdaptationState of its adaptive
  /// feedforward (control/adaptive_feedforward.hpp).
  std::uint8_t adaptation = 0;
  bool learning = false;      ///< a learned correction table is added to the joint's u_ff
  /// The parameters the feedforward used: an adaptive joint's estimate (the nominal model after a
  /// fall-back), else the model (the telemetry CSV shows them only when adaptation ≠ 0).
  PendulumParams estimate{};
  double learning_nm = 0.0;   ///< learning: the correction added to u_ff this tick (in feedforward_nm)
};

struct TelemetrySample {
  std::uint64_t tick;
  double time_s;                 ///< tick · period: the trajectory's time
  std::int64_t wake_latency_ns;  ///< wake-up − deadline
  std::int64_t compute_ns;       ///< read + control + write
  std::uint32_t status;          ///< TickStatus bits
  std::uint32_t joint_count;
  std::uint8_t fault;            ///< 0: none; else 1 + FaultKind of the active fault (safety/fault.hpp)
  bool stopping;                 ///< a controlled stop is under way
  std::uint64_t plan_id;         ///< the trajectory being followed: 0 the configured one, else a LoopPlan's
  // 64 bits: a hold goes on ticking the sample index (2³² ticks are 49.7 days at 1 kHz).
  std::uint64_t plan_sample;     ///< its sample this tick
  std::uint64_t plan_samples;    ///< its length (the hold at its end is beyond)
  std::array<TelemetryJoint, kMaxJoints> joints;
};

enum class LoopEventKind : std::uint8_t {
  started,            ///< the first tick ran
  overrun,            ///< value: periods skipped
  io_status_changed,  ///< value: the new hal::IoStatus of read/write combined
  overrun_fault,      ///< value: the OverrunFault that tripped
  fault,              ///< value: the FaultKind detected; joint: the joint it concerns
  halted,             ///< value: the hal::DriveStop sent to the drives
  stop_escalated,     ///< value: the FaultKind whose controlled stop became a quick stop; joint: the
                      ///< joint that could not come to rest inside its soft limits
};

struct LoopEvent {
  std::uint64_t tick;
  LoopEventKind kind;
  std::int64_t value;
  std::uint32_t joint = 0;
};

}  // namespace jointd
