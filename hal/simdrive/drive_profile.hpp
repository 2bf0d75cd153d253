#pragma once
// How a simulated drive behaves where real drives differ from the friendly drive jointd's first
// tests were written against (config keys `profile` and `behaviour`, config/simdrive.yaml).
// The defaults are the friendly drive: docs/design.md's default mapping on every SYNC, velocity in
// increments/s, 0x6061 following 0x6060 at once, a SYNC watchdog, no warnings. "As shipped"
// (as_shipped(), config/simdrive-as-shipped.yaml) is a drive out of its box: its own factory
// mapping, event-driven, velocity in 0.001 rpm, a mode switch that takes time, warnings at boot,
// bit 12 only once the timing objects are written, no SYNC watchdog, 0x6076 zero until written.
// Plain data, built at start-up (it holds a string and a vector: not for the tick to copy).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/can/pdo_map.hpp"

namespace jointd::simdrive {

/// One PDO as the drive stores it (what reset communication restores): the communication
/// parameter 0x1400+k / 0x1800+k and the mapping 0x1600+k / 0x1A00+k.
struct StoredPdo {
  /// Sub 1 without the node: 0 = the predefined connection set's COB-ID for the node
  /// (RPDO k+1: 0x200 + 0x100·k + n, TPDO k+1: 0x180 + 0x100·k + n); else this 11-bit COB-ID.
  std::uint16_t cob_id = 0;
  bool valid = false;                                               ///< bit 31 of sub 1 clear
  std::uint8_t transmission_type = can::kTransmissionEventProfile;  ///< sub 2
  std::uint16_t inhibit_100us = 0;                                  ///< sub 3
  std::uint16_t event_timer_ms = 0;                                 ///< sub 5
  std::uint8_t count = 0;                                           ///< mapping sub 0
  std::array<can::MappedObject, can::kMaxMappedObjects> objects{};  ///< mapping subs 1..8
  friend bool operator==(const StoredPdo&, const StoredPdo&) = default;
};

using StoredPdos = std::array<StoredPdo, can::kMaxPdos>;

/// Statusword bit 12 in CST ("drive follows the command value").
enum class FollowBit : std::uint8_t {
  never,         ///< never set; target torque applied in operation enabled (drives that lack the bit)
  always,        ///< set in operation enabled (the friendly drive)
  needs_timing,  ///< set in operation enabled once 0x60C2 and 0x1006 were written to the SYNC
                 ///< period; until then target torque is ignored (torque 0)
};

/// What a SYNC timeout of the strict watchdog does after its EMCY 0x8100 (CiA 301's 0x1029:01
/// communication error behaviour).
enum class SyncErrorBehaviour : std::uint8_t {
  pre_operational,  ///< the node goes to pre-operational (CANopenNode's Linux reference device)
  fault,            ///< a drive fault with error code 0x8100
};

/// How 0x60C2:02 (interpolation time index, the exponent) takes a write.
enum class InterpolationExponent : std::uint8_t {
  writable,      ///< any exponent
  read_only,     ///< abort 0x06010002; it stays −3
  only_minus_3,  ///< −3 is taken, any other exponent aborted with 0x06090030 (as Nanotec drives)
};

/// What 0x6061 reads while a mode written to 0x6060 is not active yet.
enum class PendingModeDisplay : std::uint8_t { previous, minus_one };

inline constexpr std::size_t kHeartbeatConsumers = 4;  ///< 0x1016 subs 1..4

struct DriveProfile {
  // --- identity (0x1000, 0x1008, 0x1018) -------------------------------------------------
  std::uint32_t device_type = 0x00020192;  ///< CiA 402, servo drive
  std::uint32_t vendor_id = 0;             ///< no CiA-assigned vendor: a simulation
  std::uint32_t product_code = 0x00000402;
  std::uint32_t revision = 0x00010000;
  std::string device_name = "jointd-simdrive";  ///< > 4 bytes: a segmented upload

  // --- process data ---------------------------------------------------------------------
  StoredPdos rpdos = friendly_rpdos();
  StoredPdos tpdos = friendly_tpdos();

  // --- SDO ------------------------------------------------------------------------------
  /// Expedited upload responses indicate the size (0x43/0x47/0x4B/0x4F); false: 0x42.
  bool sdo_size_indicated = true;

  // --- units and limits -----------------------------------------------------------------
  /// 0x60A9 SI unit velocity of 0x606C; 0 = no 0x60A9, 0x606C in increments/s (friendly).
  std::uint32_t velocity_unit = 0;
  std::uint16_t max_torque_permille = 32767;  ///< default of 0x6072 (‰ of 0x6076)
  /// 0x6076 reads 0 after reset node and must be written (then it is read-write).
  bool rated_torque_written_by_master = false;
  std::uint32_t supported_drive_modes = 1u << 9;  ///< 0x6502: CST

  // --- modes ----------------------------------------------------------------------------
  double mode_switch_delay_s = 0.0;  ///< 0x6061 follows 0x6060 this long after the write
  PendingModeDisplay pending_mode_display = PendingModeDisplay::previous;

  // --- state machine and reactions ------------------------------------------------------
  FollowBit follow_bit = FollowBit::always;
  bool sync_watchdog = true;                 ///< quick stop + EMCY 0x8100 after sync_timeout_s without SYNC
  std::int16_t quick_stop_option = 2;        ///< default of 0x605A: 0, 1, 2, 5 or 6
  std::int16_t abort_connection_option = 1;  ///< default of 0x6007: 0..3
  /// The ramps of quick stop options 1/5 (slow-down) and 2/6 (quick stop), rad/s² of the motor;
  /// 0 = no ramp: torque off at once and the stop completes at the next SYNC (friendly).
  double slow_down_deceleration_rad_s2 = 0.0;
  double quick_stop_deceleration_rad_s2 = 0.0;
  /// The velocity loop that follows a ramp: torque = gain · (v_ramp − v), within ±0x6072.
  double brake_gain_nm_s_rad = 200.0;
  /// Defaults of 0x1016 subs 1..4 (producer node-ID << 16 | time ms; 0 = off).
  std::array<std::uint32_t, kHeartbeatConsumers> heartbeat_consumers{};

  /// 0x60C2:02 (0x60C2:01 is always writable).
  InterpolationExponent interpolation_exponent = InterpolationExponent::writable;

  // --- a real bus's imperfections (off in both profiles; docs/hil.md) ----------------------
  /// The synchronous TPDOs of every n-th SYNC after NMT start are not sent (0: none skipped)...
  std::uint32_t skip_sync_every_n = 0;
  /// ... and those of any other SYNC with this probability (random, seeded by random_seed).
  double skip_sync_probability = 0.0;
  /// TPDO1 of every n-th SYNC after NMT start is sent twice (0: never).
  std::uint32_t duplicate_tpdo_every_n = 0;
  /// Every TPDO is sent with DLC 8, zero bytes after the mapped ones.
  bool pad_tpdos = false;
  /// False: event-driven TPDOs go out only on a change of their data (and by their event timer),
  /// never on entering operational (Elmo-style).
  bool event_tpdos_on_start = true;
  /// False: the heartbeat goes out only on its period, never at once on an NMT state change.
  bool heartbeat_on_state_change = true;
  /// CANopenNode's SYNC consumer: from the first SYNC in pre-operational or operational on, no
  /// SYNC for sync_watchdog_factor × 0x1006 (when 0x1006 ≠ 0) → EMCY 0x8100 and
  /// sync_error_behaviour; the next SYNC clears the error (EMCY 0x0000). Independent of
  /// sync_watchdog (the friendly drive's quick stop after sync_timeout_s).
  bool strict_sync_watchdog = false;
  double sync_watchdog_factor = 1.5;  ///< CANopenNode: 1.5
  SyncErrorBehaviour sync_error_behaviour = SyncErrorBehaviour::pre_operational;
  /// SYNCs received this long after NMT start are ignored (no TPDO, no RPDO applied).
  double ignore_syncs_after_start_s = 0.0;
  /// Every SDO answer goes out this long after its request.
  double sdo_answer_delay_s = 0.0;
  /// The synchronous TPDOs (sampled at the SYNC) go out this long after it: uniform in
  /// [min, max] per SYNC (random, seeded); 0, 0: in the same call.
  double sync_answer_delay_min_s = 0.0;
  double sync_answer_delay_max_s = 0.0;
  /// The seed of the drive's random choices (skip_sync_probability, sync_answer_delay); each node
  /// mixes in its node-ID.
  std::uint64_t random_seed = 1;

  // --- errors ---------------------------------------------------------------------------
  /// Warnings the drive reports at every boot (after the boot-up message): an EMCY each, in
  /// 0x1001 and 0x1003 and statusword bit 7 from then on; never reset (no EMCY 0x0000).
  std::vector<std::uint16_t> boot_warnings;

  friend bool operator==(const DriveProfile&, const DriveProfile&) = default;

  static StoredPdos friendly_rpdos() noexcept;
  static StoredPdos friendly_tpdos() noexcept;
  /// The drive out of its box (see the file comment); config/simdrive-as-shipped.yaml spells it.
  static DriveProfile as_shipped();
};

}  // namespace jointd::simdrive
