#pragma once
// What the RT loop reports, as fixed-size records pushed through SPSC rings (no allocation, no
// locks, no logging on the RT thread): one TelemetrySample per tick, and a LoopEvent whenever
// something changes that a person should read in the log.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "control/adaptive_feedforward.hpp"
#include "control/control_step.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum.hpp"
#include "safety/fault.hpp"

namespace jointd {

// An optional enum in a fixed-size record (TelemetrySample::fault, TelemetryJoint::adaptation,
// LoopSnapshot::fault) is one byte: 0 none, else 1 + the enumerator. encode_optional() and
// decode_optional() are the one place that knows it.

/// The enumerators of each enum recorded so (0 … count − 1).
template <typename Enum>
inline constexpr std::size_t kRecordedEnumCount = 0;
template <>
inline constexpr std::size_t kRecordedEnumCount<FaultKind> = kFaultKindCount;
template <>
inline constexpr std::size_t kRecordedEnumCount<AdaptationState> = kAdaptationStateCount;

template <typename Enum>
constexpr std::uint8_t encode_optional(std::optional<Enum> value) noexcept {
  static_assert(kRecordedEnumCount<Enum> > 0 && kRecordedEnumCount<Enum> < 256);
  return value ? static_cast<std::uint8_t>(1 + static_cast<unsigned>(*value)) : std::uint8_t{0};
}

/// The enumerator a byte holds: none for 0, and none for a byte beyond the enum (tell the two
/// apart by code != 0, e.g. to show "unknown").
template <typename Enum>
constexpr std::optional<Enum> decode_optional(std::uint8_t code) noexcept {
  static_assert(kRecordedEnumCount<Enum> > 0 && kRecordedEnumCount<Enum> < 256);
  if (code == 0 || code > kRecordedEnumCount<Enum>) return std::nullopt;
  return static_cast<Enum>(code - 1);
}

/// Status bits of a tick (TelemetrySample::status).
enum TickStatus : std::uint32_t {
  kTickOverrun = 1u << 0,       ///< the tick woke more than one period late
  kTickFeedbackLate = 1u << 1,  ///< some joint's feedback missed the tick's budget: its last sample is held
  kTickSendFailed = 1u << 2,    ///< a command could not be queued
  kTickBusError = 1u << 3,      ///< the bus reported an error
  kTickDriveFault = 1u << 4,    ///< a drive reports a fault
};

/// One joint's tick in telemetry: the control step's output, and what the tick adds about its
/// feedforward.
struct TelemetryJoint {
  StepOutput step{};  ///< as the control step computed it (its estimate: in the CSV only when adaptation ≠ 0)
  /// The AdaptationState of the joint's adaptive feedforward (control/adaptive_feedforward.hpp),
  /// encode_optional()'s byte: 0 when it does not adapt.
  std::uint8_t adaptation = 0;
  bool learning = false;     ///< a learned correction table is added to the joint's u_ff
  double learning_nm = 0.0;  ///< learning: the correction added to u_ff this tick (in step.feedforward_nm)
};

struct TelemetrySample {
  std::uint64_t tick;
  double time_s;                 ///< tick · period: the trajectory's time
  std::int64_t wake_latency_ns;  ///< wake-up − deadline
  std::int64_t compute_ns;       ///< read + control + write
  std::uint32_t status;          ///< TickStatus bits
  std::uint32_t joint_count;
  std::uint8_t fault;     ///< the active FaultKind (safety/fault.hpp), encode_optional()'s byte
  bool stopping;          ///< a controlled stop is under way
  std::uint64_t plan_id;  ///< the trajectory being followed: 0 the configured one, else a LoopPlan's
  // 64 bits: a hold goes on ticking the sample index (2³² ticks are 49.7 days at 1 kHz).
  std::uint64_t plan_sample;   ///< its sample this tick
  std::uint64_t plan_samples;  ///< its length (the hold at its end is beyond)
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
