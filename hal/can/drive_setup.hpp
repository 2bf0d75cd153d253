#pragma once
// What the CiA 402 master configures on one drive at every start, and how it reads the drive's
// units: the config's `joints[].drive` block as the master takes it (docs/drives.md lists every
// key, what it is written to and its default). Plain values, built at start-up.

#include <chrono>
#include <cstdint>
#include <optional>

#include "hal/can/cob_id.hpp"
#include "hal/can/drive_units.hpp"
#include "hal/can/pdo_map.hpp"

namespace jointd::can {

/// The velocity unit of 0x606C, as 0x60A9 (SI unit velocity) codes it.
enum class VelocitySource : std::uint8_t {
  read_60a9,   ///< read 0x60A9 and convert; a drive without 0x60A9 (abort 0x06020000) uses `velocity_unit`
  configured,  ///< `velocity_unit` as given, 0x60A9 not read
};

/// CiA 402 0x6007 abort connection option code: what the drive does when it loses the master
/// (its consumer heartbeat times out).
enum class AbortConnectionOption : std::int16_t { none = 0, fault = 1, disable_voltage = 2, quick_stop = 3 };

struct DriveSetup {
  NodeId node = *NodeId::from(1);

  // --- mechanics and units ---------------------------------------------------------------
  double increments_per_revolution = 1048576.0;  ///< of the motor's encoder
  /// Motor revolutions per joint revolution: joint torque = motor torque × ratio, joint angle =
  /// motor angle / ratio. > 0.
  double gear_ratio = 1.0;
  int direction = 1;  ///< +1, or −1 when the drive's positive sense is the joint's negative
  /// The encoder reading (increments) at θ = 0; with zero_at_start, the reading at start-up is.
  std::int32_t position_offset_inc = 0;
  bool zero_at_start = false;
  VelocitySource velocity_source = VelocitySource::read_60a9;
  /// The 0x60A9 code of 0x606C's unit when it is not read (or the drive has no 0x60A9); the
  /// special value kVelocityIncrementsPerSecond is increments per second (no 0x60A9 code).
  std::uint32_t velocity_unit = kVelocityIncrementsPerSecond;
  /// 0x6076 motor rated torque (mN·m) to write when > 0 (drives that ship with 0); else read.
  std::uint32_t rated_torque_mnm = 0;
  double torque_limit_nm = 10.0;  ///< joint torque; every command is saturated to ±this

  // --- identity ---------------------------------------------------------------------------
  std::optional<std::uint32_t> expected_vendor_id;     ///< 0x1018:01, refused when different
  std::optional<std::uint32_t> expected_product_code;  ///< 0x1018:02, refused when different

  // --- process data -----------------------------------------------------------------------
  PdoMapping mapping = default_mapping(node);  ///< written by SDO, CiA 301's procedure

  // --- drive-side reactions and options -----------------------------------------------------
  /// 0x6072 max torque (‰ of rated torque) written from limits.max_torque_nm when true.
  bool write_max_torque = true;
  std::optional<std::int16_t> quick_stop_option_code;                          ///< 0x605A, written when given
  AbortConnectionOption abort_connection = AbortConnectionOption::quick_stop;  ///< 0x6007
  // --- PDO and EMCY timers (the can.* keys, docs/drives.md "Timers"), optional objects ------
  /// 0x18xx:05 event timer of each event-driven TPDO (type 254/255): the drive sends it at least
  /// this often, changed or not (0: only on its events).
  std::uint16_t tpdo_event_timer_ms = 10;
  /// 0x18xx:03 inhibit time of each event-driven TPDO: the least time between two of its frames.
  std::uint16_t tpdo_inhibit_time_100us = 0;
  /// 0x14xx:05 of each synchronous RPDO, the drive's deadline monitoring: no RPDO for this long
  /// is its communication error (0: not monitored). Event-driven RPDOs (sent on a change only)
  /// get 0.
  std::uint16_t rpdo_deadline_ms = 100;
  std::uint16_t emcy_inhibit_time_100us = 100;  ///< 0x1015: the least time between two EMCYs

  /// Wait after operation enabled until statusword bit 12 ("drive follows the command value",
  /// CST) is set, and treat it falling as the fault `drive_not_following`. Not all drives set it.
  bool follows_command_bit = true;
};

}  // namespace jointd::can
