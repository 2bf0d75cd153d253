#pragma once
// The telemetry CSV: one row per joint per tick, the same in jointd's telemetry file and in every
// flight record, so that one reader takes both. The columns, after the tracking ones that every
// CSV of jointd starts with (io/tracking_csv.hpp):
//   tick             the loop's tick
//   wake_latency_us  wake-up − deadline, µs
//   compute_us       read + control + write, µs
//   status           TickStatus bits (loop/telemetry.hpp): 1 overrun, 2 feedback late,
//                    4 send failed, 8 bus error, 16 drive fault
//   u_cmd_nm         the controller's command before the limits (u_nm is what was sent), N·m
//   limit_flags      TorqueLimitFlag bits (control/joint_limits.hpp): 1 saturated,
//                    2 rate limited, 4 not finite (the last good torque was kept)
//   fault            the active fault's name (safety/fault.hpp), or none
//   inertia_hat_kgm2, damping_hat_nms, gravity_torque_hat_nm
//                    adaptive feedforward: the I, b, mgl_e it used this tick (jointsim's run
//                    files name them so too); empty when the joint's feedforward does not adapt
//   adaptation       adapting, or fallen_back (diverged: the nominal model is used, and shown
//                    above); empty when it does not adapt
//   u_learn_nm       iterative learning: the correction added to u_ff this tick (u_ff_nm
//                    includes it), N·m; empty when the joint does not learn
// Not real-time (stdio): for the telemetry writer thread.

#include <cstdint>
#include <cstdio>
#include <string_view>

#include "loop/telemetry.hpp"

namespace jointd {

/// The header line, with its line end.
void write_telemetry_csv_header(std::FILE* f);

/// The sample's rows, one per joint, each with its line end.
void write_telemetry_csv_rows(std::FILE* f, const TelemetrySample& sample);

/// TelemetrySample::fault as the fault column shows it: "none", a FaultKind's name, or "unknown"
/// for a value outside the table.
std::string_view telemetry_fault_name(std::uint8_t fault) noexcept;

/// TelemetryJoint::adaptation as the adaptation column shows it: empty (not adaptive),
/// "adapting", "fallen_back", or "unknown" for a value outside AdaptationState.
std::string_view telemetry_adaptation_name(std::uint8_t adaptation) noexcept;

}  // namespace jointd
