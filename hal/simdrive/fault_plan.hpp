#pragma once
// What one simulated drive is told to do wrong, for the master's safety tests (config key
// `faults`, command line --inject). Plain data, filled at start-up.
//
// Timed faults fire at `at_s` on the injection clock, which starts at the drive's first NMT start
// (entering operational) and is not restarted by later NMT commands; each fires once per process:
//   lockstep   at the SYNC with index k = ⌈at_s / period_s⌉, counting the SYNCs the drive
//              processed since that NMT start from 0 (SYNC k is the master's tick k, t = k·period);
//   realtime   when the wall time since that NMT start reaches at_s (malformed frames: at the
//              first SYNC from then on).

#include <cstdint>
#include <limits>
#include <vector>

#include "hal/can/sdo.hpp"
#include "hal/can/sdo_abort.hpp"
#include "hal/simdrive/emergency_codes.hpp"

namespace jointd::simdrive {

/// The wrong frame a drive sends in place of (or besides) its normal answer to a SYNC.
enum class MalformedFrame : std::uint8_t {
  tpdo1_wrong_dlc,           ///< TPDO1 with 7 instead of 8 data bytes, in place of TPDO1
  unsolicited_sdo_response,  ///< an SDO read response (statusword) nobody asked for, besides TPDOs
  foreign_node_tpdo1,        ///< TPDO1 on the COB-ID of node n % 127 + 1, in place of TPDO1
  no_answer,                 ///< no synchronous TPDO at all (consecutive misses)
};

struct FaultPlan {
  /// The drive detects an internal fault: fault reaction active → fault, EMCY, torque off.
  struct DriveFault {
    double at_s = 0.0;
    std::uint16_t error_code = emcy_code::kDefaultDriveFault;
  };
  struct Malformed {
    double at_s = 0.0;
    MalformedFrame frame = MalformedFrame::tpdo1_wrong_dlc;
    int count = 1;  ///< on this many consecutive SYNCs
  };
  /// Every SDO request (read or write) to `object` is answered with this abort; a write is not
  /// performed.
  struct SdoAbort {
    can::ObjectAddress object;
    can::SdoAbortCode code = can::SdoAbortCode::general_error;
  };
  /// A mapping entry the drive refuses (sub 1..8 of 0x1600+k / 0x1A00+k): any write of an
  /// entry with this index and sub-index is answered with `code`, whatever its bit length.
  struct RefusedMapping {
    can::ObjectAddress object;
    can::SdoAbortCode code = can::SdoAbortCode::object_not_mappable;
  };
  /// A warning: an EMCY with this code, and from then on statusword bit 7 (warning) and the
  /// code's error register bits, until reset node; the drive stays in its power state.
  struct Warning {
    double at_s = 0.0;
    std::uint16_t error_code = emcy_code::kDefaultWarning;
  };
  /// The synchronous TPDOs of the SYNC due at at_s go out delay_s after it: one late answer.
  struct LateAnswer {
    double at_s = 0.0;
    double delay_s = 0.0;
  };
  static constexpr int kEveryBootUp = std::numeric_limits<int>::max();

  std::vector<DriveFault> drive_faults;
  /// From this time on the drive is dead to the bus: it ignores every frame and sends nothing
  /// (no PDO, SDO, EMCY or heartbeat). Its own SYNC watchdog still removes the torque.
  std::vector<double> go_silent_at_s;
  std::vector<Malformed> malformed;
  std::vector<Warning> warnings;
  std::vector<LateAnswer> late_answers;
  /// The drive reboots (a power glitch, its own watchdog): reset node, so a boot-up frame, then
  /// pre-operational with the stored PDO mapping (as shipped) and the power state machine
  /// restarted; the load keeps moving.
  std::vector<double> reboot_at_s;
  /// The first this-many boot-up messages are not sent (kEveryBootUp: none is ever sent).
  int boot_ups_to_drop = 0;
  std::vector<SdoAbort> sdo_aborts;
  /// Fault reset is ignored and the fault survives reset node: the drive never leaves fault.
  bool refuse_fault_reset = false;
  std::vector<RefusedMapping> refused_mappings;
  /// 0x6061 never follows 0x6060: the drive never reaches the mode, so never operation enabled.
  bool mode_never_reached = false;
};

}  // namespace jointd::simdrive
