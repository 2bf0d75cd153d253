#pragma once
// What a backend with real drives knows of each drive, as fixed-size plain data the real-time
// side copies every tick into the loop's snapshot (JointBus::drive_states, LoopSnapshot::drives):
// the raw words and counters only; the text (power state, EMCY meaning) is decoded by the reader
// (daemon/drive_report.hpp). All zero for a backend without drives (the in-process plant).

#include <cstdint>

namespace jointd::hal {

struct DriveState {
  std::uint8_t bus = 0;              ///< index of the drive's bus in the backend
  std::uint8_t node = 0;             ///< its node-ID; 0: no drive
  std::uint16_t statusword = 0;      ///< 0x6041, the last TPDO's
  std::int8_t mode_display = 0;      ///< 0x6061, the last TPDO's that maps it (0: not mapped, or none yet)
  std::uint8_t error_register = 0;   ///< 0x1001 as the last EMCY carried it
  std::uint16_t last_emcy_code = 0;  ///< 0: none since start-up, or the drive reset its errors
  std::int64_t last_emcy_at_ns = 0;  ///< MonotonicClock time of the last EMCY; 0: none
  std::uint64_t emcys = 0;           ///< EMCYs other than error resets
  std::uint64_t warnings = 0;        ///< rising edges of statusword bit 7
  std::uint64_t missed_answers = 0;  ///< ticks without this drive's answer by the deadline
  std::uint64_t late_answers = 0;    ///< answers after the deadline, before the next SYNC
  std::uint64_t duplicate_tpdos = 0;
  std::uint64_t long_tpdos = 0;              ///< longer than the mapping: used
  std::uint64_t short_tpdos = 0;             ///< shorter than the mapping: dropped
  std::uint64_t malformed_frames = 0;        ///< on its COB-IDs, not decodable
  std::uint64_t rx_dropped = 0;              ///< frames the kernel dropped on its bus's socket (the bus's count)
  std::int64_t enabling_latency_max_ns = 0;  ///< SYNC → its last TPDO, the largest while enabling (start-up)
  std::int64_t latency_last_ns = 0;          ///< the same, the last on-time cycle
  std::int64_t latency_max_ns = 0;           ///< the same, the largest since enabling
};

}  // namespace jointd::hal
