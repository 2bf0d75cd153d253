#pragma once
// The timing budget of one CAN bus (docs/drives.md, "The bus timing budget"): from the
// drives' PDO mappings, the control period, the bitrate and the SYNC counter, how much of each
// period the cyclic frames take on the wire and whether a cycle's chain of events fits in it.
//
// Frames are counted worst case, 55 + 10·n bits with bit stuffing (hal/can/bus_load.hpp):
// - the worst cycle: SYNC (1 data byte when it carries a counter), every synchronous TPDO
//   (transmission type 1..240) of every drive as if all were due on the same SYNC (they are, on
//   every SYNC that is a multiple of all their dividers), and every synchronous RPDO;
// - the average load: the same with a TPDO of type n counted on 1/n of the cycles;
// - the latency chain: SYNC on the wire → drive latency (SYNC → the first TPDO) → all those
//   TPDOs → compute (kComputeAllowance) → all the RPDOs. The last RPDO must be on the wire before
//   the next SYNC, or the drive applies the command one period later than the loop assumes.
// Event-driven PDOs (transmission type 254/255) are not in these sustained figures: a drive sends
// an event-driven TPDO at once when its content changes (a statusword's state change reaches the
// master within the tick it happens in), the master sends an event-driven RPDO only when its
// content changes (the controlword, while enabling and stopping); the 30 % kept free below the
// warning threshold carries them.
//
// Verdict: refused when the worst cycle exceeds the period or the latency chain does; a warning
// when the worst cycle exceeds kBusTimeWarningFraction of it; ok otherwise.
//
// Pure, no I/O. The bit-time functions are noexcept and allocation-free; check_bus_timing builds
// its messages (start-up and --check-config only).

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "hal/can/drive_setup.hpp"

namespace jointd::can {

/// Above this fraction of the period the cycle's bus time is a warning: the rest is what
/// event-driven frames, EMCYs, heartbeats, SDOs and retransmissions after an error frame share.
inline constexpr double kBusTimeWarningFraction = 0.70;

/// The loop's time between the last TPDO in and the first RPDO out: unpack, controller, limits,
/// pack, and the send() syscalls. A master tick with all its socket I/O took 17–47 µs of CPU for
/// 1–3 drives (docs/performance.md, "The CAN path"), the controller under 1 µs of it; 50 µs is
/// the 3-drive figure with a margin, on a controller whose loop runs on an isolated CPU.
inline constexpr std::chrono::nanoseconds kComputeAllowance = std::chrono::microseconds(50);

/// Worst-case bits per cycle of one bus, by kind (55 + 10·n each).
struct CycleBits {
  unsigned sync = 0;               ///< the SYNC frame
  unsigned tpdos = 0;              ///< every synchronous TPDO of every drive, all due at once
  unsigned rpdos = 0;              ///< every synchronous RPDO of every drive
  unsigned event_driven_pdos = 0;  ///< how many PDOs (TPDOs and RPDOs) are event-driven: not counted

  constexpr unsigned total() const noexcept { return sync + tpdos + rpdos; }
};

/// The worst cycle's frame bits of these drives' mappings.
CycleBits cycle_bits(std::span<const DriveSetup> drives, std::uint8_t sync_counter_overflow) noexcept;

/// Average bus load of the cyclic frames (1.0 = 100 %): per cycle a SYNC, every synchronous RPDO,
/// and every synchronous TPDO on 1/n of the cycles (transmission type n). Event-driven PDOs are not
/// counted: their rate is their content's. Preconditions: rate_hz ≥ 0, bitrate_bit_s > 0.
double cyclic_bus_load(std::span<const DriveSetup> drives, double rate_hz, double bitrate_bit_s,
                       std::uint8_t sync_counter_overflow = 0) noexcept;

/// Worst-case time on the bus of one cycle's feedback: SYNC and every synchronous TPDO of every
/// drive (all due at once), at bitrate_bit_s (> 0), rounded up to the nanosecond. The master's
/// derived feedback budget is this plus the drive latency (Cia402Bus::feedback_budget).
std::chrono::nanoseconds cycle_feedback_bus_time(std::span<const DriveSetup> drives, double bitrate_bit_s,
                                                 std::uint8_t sync_counter_overflow = 0) noexcept;

enum class BusTimingVerdict : std::uint8_t { ok, warning, refused };

/// One bus's budget, in numbers.
struct BusTiming {
  CycleBits bits;
  double cycle_fraction = 0.0;                ///< the worst cycle's bus time / period (1.0 = 100 %)
  double average_load = 0.0;                  ///< cyclic_bus_load at the period's rate
  std::chrono::nanoseconds latency_chain{0};  ///< SYNC → drive latency → TPDOs → compute → RPDOs
  BusTimingVerdict verdict = BusTimingVerdict::ok;
};

/// The budget of one bus and what to tell the user about it.
struct BusTimingReport {
  BusTiming timing;
  /// The numbers, for the start-up log and --check-config, e.g. "bus can0: 3 drives at 1000 Hz,
  /// 1 Mbit/s: cycle 685 bits = 68.5 % of the period (SYNC 55, TPDOs 405, RPDOs 225), average
  /// load 68.5 %; latency chain 0.935 ms of the 1 ms period; 6 event-driven PDOs not counted".
  std::string summary;
  /// Set when the verdict is warning: the summary, why, and the options.
  std::optional<std::string> warning;
  /// Set when the verdict is refused: the summary, which limit is passed, and the options (another
  /// bus, the compact mapping, a longer period). The config reader decides whether it is an error
  /// (a real bus) or a note (a virtual one, which has no bitrate).
  std::optional<std::string> refusal;
};

/// The budget of the bus `bus_name` carrying `drives` (their mappings) at `period` (> 0) and
/// `bitrate_bit_s` (> 0), with SYNC counter overflow `sync_counter_overflow` (0: SYNC without data;
/// 2..240: with a 1-byte counter) and `drive_latency` (SYNC → a drive's first TPDO). Not real-time.
BusTimingReport check_bus_timing(std::string_view bus_name, std::span<const DriveSetup> drives,
                                 std::chrono::nanoseconds period, double bitrate_bit_s,
                                 std::uint8_t sync_counter_overflow, std::chrono::nanoseconds drive_latency,
                                 std::chrono::nanoseconds compute_allowance = kComputeAllowance);

}  // namespace jointd::can
