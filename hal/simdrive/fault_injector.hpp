#pragma once
// Runs a FaultPlan: keeps the injection clock (see fault_plan.hpp) and tells the drive which
// injected faults are due. After construction noexcept and allocation-free (real-time safe).

#include <chrono>

#include <cstdint>
#include <optional>
#include <vector>
#include "util/monotonic_clock.hpp"

#include "hal/simdrive/drive_plant.hpp"
#include "hal/simdrive/fault_plan.hpp"

namespace jointd::simdrive {

class FaultInjector {
 public:
  using Time = MonotonicClock::time_point;

  /// What is due now. drive_fault: the EMCY code of a fault to raise (one per call; a second
  /// fault due at the same moment follows at the next call).
  struct Due {
    std::optional<std::uint16_t> drive_fault;
    std::optional<std::uint16_t> warning;  ///< the EMCY code of a warning to raise (one per call)
    bool go_silent = false;
    bool reboot = false;
  };
  /// At a SYNC, also the malformed frames to send in answer to it.
  struct SyncDue : Due {
    bool tpdo1_wrong_dlc = false;
    bool unsolicited_sdo_response = false;
    bool foreign_node_tpdo1 = false;
    bool no_answer = false;
    std::optional<double> answer_delay_s;  ///< this SYNC's TPDOs go out this long after it
  };

  /// Precondition: period_s > 0.
  FaultInjector(FaultPlan plan, PlantClock clock, double period_s);

  /// Starts the injection clock at the first NMT start; later calls do nothing.
  void on_nmt_start(Time now) noexcept;
  /// The faults due at a SYNC at `now` (lockstep: by the SYNC's index, which this call counts).
  SyncDue at_sync(Time now) noexcept;
  /// The faults due at `now` between SYNCs: realtime only (in lockstep, time is counted in SYNCs).
  Due at_time(Time now) noexcept;
  /// Realtime: when the next drive fault or silence is due; std::nullopt when none is pending.
  std::optional<Time> next_deadline() const noexcept;

  /// True when this boot-up message is to be dropped (counts it).
  bool drop_boot_up() noexcept;
  /// The abort to answer any SDO request for `object` with, if one was injected.
  std::optional<can::SdoAbortCode> sdo_abort_for(can::ObjectAddress object) const noexcept;
  bool refuses_fault_reset() const noexcept { return plan_.refuse_fault_reset; }
  /// The abort to answer a write of mapping entry `entry` (index << 16 | sub << 8 | bits) with.
  std::optional<can::SdoAbortCode> mapping_abort_for(std::uint32_t entry) const noexcept;
  bool mode_never_reached() const noexcept { return plan_.mode_never_reached; }

 private:
  struct Timed {
    double at_s = 0.0;
    std::int64_t at_sync = 0;  // lockstep: ⌈at_s / period_s⌉
    int remaining = 1;         // how often it still fires
  };
  Timed timed(double at_s, int count) const noexcept;
  /// Fires `t` once if it is due: by SYNC index (sync_index set) or by time.
  bool fire(Timed& t, std::optional<std::int64_t> sync_index, Time now) noexcept;
  Due due(std::optional<std::int64_t> sync_index, Time now) noexcept;

  FaultPlan plan_;
  PlantClock clock_;
  double period_s_;
  std::vector<Timed> drive_faults_;  // parallel to plan_.drive_faults
  std::vector<Timed> silences_;      // parallel to plan_.go_silent_at_s
  std::vector<Timed> reboots_;       // parallel to plan_.reboot_at_s
  std::vector<Timed> malformed_;     // parallel to plan_.malformed
  std::vector<Timed> warnings_;      // parallel to plan_.warnings
  std::vector<Timed> late_answers_;  // parallel to plan_.late_answers
  std::optional<Time> started_at_;
  std::int64_t syncs_since_start_ = 0;
  int boot_ups_dropped_ = 0;
};

}  // namespace jointd::simdrive
