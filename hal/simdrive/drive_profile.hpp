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
  bool valid = false;  ///< bit 31 of sub 1 clear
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
  bool sync_watchdog = true;  ///< quick stop + EMCY 0x8100 after sync_timeout_s without SYNC
  std::int16_t quick_stop_option = 2;      ///< default of 0x605A: 0, 1, 2, 5 or 6
  std::int16_t abort_connection_option = 1;  ///< default of 0x6007: 0..3
  /// The ramps of quick stop options 1/5 (slow-down) and 2/6 (quick stop), rad/s² of the motor;
  /// 0 = no ramp: torque off at once and the stop completes at the next SYNC (friendly).
  double slow_down_deceleration_rad_s2 = 0.0;
  double quick_stop_deceleration_rad_s2 = 0.0;
  /// The velocity loop that follows a ramp: torque = gain · (v_ramp − v), within ±0x6072.
  double brake_gain_nm_s_rad = 200.0;
  /// Defaults of 0x1016 subs 1..4 (producer node-ID << 16 | time ms; 0 = off).
  std::array<std::uint32_t, kHeartbeatConsumers> heartbeat_consumers{};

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
