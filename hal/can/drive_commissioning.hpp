#pragma once
// Commissioning: what the CiA 402 master writes and reads on one drive, by SDO, in
// pre-operational, at every start, so that a drive as it ships (its own mapping, units, reactions)
// runs like the one jointd expects. docs/drives.md lists it object by object; in order:
//
//   identity    0x1000 (profile 402, else refused), 0x1018:01 / :02 when expected values are
//               configured (refused when different), 0x1008 device name (for the log; optional,
//               its first 64 bytes)
//   PDOs        per RPDO/TPDO 1..4 used, CiA 301's procedure: sub 1 COB-ID with bit 31 set (as the
//               drive had it), mapping sub 0 = 0, entries, sub 0 = count, sub 2 transmission
//               type, the timers (an event-driven TPDO's sub 3 inhibit time and sub 5 event
//               timer, a synchronous RPDO's sub 5 deadline), sub 1 the COB-ID with bit 31 clear;
//               every PDO not used: bit 31 set
//   timing      0x1019 when configured (while 0x1006 is 0), 0x1006 = period in µs, 0x60C2:01/:02
//               = period as value × 10^exponent s (exponent −3 first, the drive's own kept)
//   mode        0x6502 bit 9 (CST) where the drive has it, 0x6060 = 10, 0x6061 polled until 10
//   units       0x60A9 (when read and present) → velocity factor; 0x6076 written when configured
//               (unless read-only), read, > 0; 0x6064 read when the offset is taken at start
//   limits      0x6072 from the joint's torque limit, 0x605A when configured, 0x1015 EMCY inhibit
//   heartbeat   0x1017, 0x1016:01 = master << 16 | consumer ms, 0x6007
//   state       0x6041 read: the first known statusword
//
// Optional objects (all but 0x1000, the PDO records, 0x6060/0x6061, 0x6076 and 0x6041; docs/
// drives.md lists them) are read before they are written, and written only when they differ: a
// drive without one, or with it read-only, keeps its own value, noted in the report; a failed
// read of one never stops start-up.
//
// Start-up only, not real-time. Every failure throws CanError naming the node, the object, the
// value and the drive's abort text ("node 3: object 0x1A00:01: SDO write of 1614807056 aborted by
// the drive: object cannot be mapped to the PDO (0x06040041)").

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "hal/can/cob_id.hpp"
#include "hal/can/drive_setup.hpp"
#include "hal/can/drive_units.hpp"
#include "hal/can/sdo_client.hpp"

namespace jointd::can {

/// What every drive of the bus gets alike.
struct CommissioningSettings {
  std::chrono::nanoseconds period{std::chrono::milliseconds(1)};          ///< SYNC period: 0x1006, 0x60C2
  std::chrono::nanoseconds mode_switch_timeout{std::chrono::seconds(5)};  ///< 0x6061 to follow 0x6060
  std::chrono::nanoseconds mode_poll_interval{std::chrono::milliseconds(20)};
  NodeId master_node = *NodeId::from(127);  ///< the producer in 0x1016:01
  /// 0x1016:01's time: the drive reacts (0x6007) when the master's heartbeat does not come for
  /// this long. 0: neither 0x1016 nor 0x6007 is written.
  std::uint16_t consumer_time_ms = 300;
  std::uint16_t heartbeat_producer_ms = 0;            ///< 0x1017 (0: the drive sends none)
  std::optional<std::uint8_t> sync_counter_overflow;  ///< 0x1019 when given
};

/// What commissioning found out and set.
struct CommissionedDrive {
  DriveUnits units;               ///< with the drive's rated torque, velocity unit and offset
  std::uint32_t device_type = 0;  ///< 0x1000
  std::string device_name;        ///< 0x1008 (its first 64 bytes); empty when the drive has none
  /// 0x6041 read by SDO at the end, in pre-operational: the drive's state before any TPDO.
  std::uint16_t statusword = 0;
  /// 0x1017 as the drive has it now: what it produces (0: none, or it has no 0x1017).
  std::uint16_t heartbeat_producer_ms = 0;
  /// One line for the log: identity, units, and what was skipped or kept: ", no 0x60A9" (the
  /// drive has none), ", 0x6076 read-only (2500, not 2000)", ", 0x1008 not read (no valid answer)".
  std::string report;
};

/// The units the config alone gives (gear, direction, offset, increments per revolution, the
/// configured velocity unit); rated torque 1 N·m until 0x6076 is read.
DriveUnits configured_units(const DriveSetup& setup) noexcept;

/// How a drive took the safe start (0x6040 = 0, 0x6071 = 0).
enum class SafeStart : std::uint8_t {
  zeroed,   ///< both written
  silent,   ///< no answer: not booted, or in NMT stopped (which answers no SDO); reset next
  refused,  ///< the drive aborted the write: it may hold its state; reset node, not communication
};
/// Step 0: a drive still enabled by a crashed run must not keep its old torque. Does not throw
/// for a silent or refusing drive (the NMT reset that follows deals with it); a socket failure
/// throws.
SafeStart safe_start(SdoClient& sdo, NodeId node);

/// Runs everything above on one booted drive in pre-operational.
CommissionedDrive commission_drive(SdoClient& sdo, const DriveSetup& setup, const CommissioningSettings& settings);

/// 0x60C2: the period as value (u8) × 10^exponent s.
struct InterpolationPeriod {
  std::uint8_t value = 0;
  std::int8_t exponent = 0;
  friend bool operator==(const InterpolationPeriod&, const InterpolationPeriod&) = default;
};
/// The period at this exponent (−9..0), exactly; nullopt when it is not a whole number ≤ 255 of 10^exponent s.
std::optional<InterpolationPeriod> interpolation_period(std::chrono::nanoseconds period, std::int8_t exponent) noexcept;
/// The period at the exponent jointd prefers: −3 (milliseconds; some drives take no other), else
/// the first of −4 … −9, −2 … 0 that expresses it (1 ms → {1, −3}, 100 ms → {100, −3},
/// 250 µs → {25, −5}); nullopt when none does.
std::optional<InterpolationPeriod> interpolation_period(std::chrono::nanoseconds period) noexcept;

}  // namespace jointd::can
