#pragma once
// Test helpers: one SimDrive on node 1 driven by hand-made frames, with the time advanced
// explicitly (no clock), and the frames it answers with collected into vectors.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "../can/frame_testing.hpp"
#include "hal/can/cia402_objects.hpp"
#include "hal/can/cob_id.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo.hpp"
#include "hal/can/sync.hpp"
#include "hal/simdrive/sim_drive.hpp"

namespace jointd::simdrive::test {

using namespace std::chrono_literals;
using can::Frame;
using can::test::frame;
using Frames = std::vector<Frame>;

inline const can::NodeId kNode = *can::NodeId::from(1);

/// The fields of docs/design.md's default mapping that `f` carries (kNode's RPDO1, TPDO1 or
/// TPDO2, hal/can/pdo_map.hpp); the others zero.
inline can::ProcessData process_data(const Frame& f) {
  can::ProcessData d;
  for (const can::PdoLayout& l : {can::default_rpdo1(kNode), can::default_tpdo1(kNode), can::default_tpdo2(kNode)})
    (void)can::unpack_pdo(l, f, d);
  return d;
}

// docs/design.md's statusword table: `statusword & mask == value`.
struct StatePattern {
  std::uint16_t mask;
  std::uint16_t value;
};
inline constexpr StatePattern kNotReadyToSwitchOn{0x4F, 0x00};
inline constexpr StatePattern kSwitchOnDisabled{0x4F, 0x40};
inline constexpr StatePattern kReadyToSwitchOn{0x6F, 0x21};
inline constexpr StatePattern kSwitchedOn{0x6F, 0x23};
inline constexpr StatePattern kOperationEnabled{0x6F, 0x27};
inline constexpr StatePattern kQuickStopActive{0x6F, 0x07};
inline constexpr StatePattern kFaultReactionActive{0x4F, 0x0F};
inline constexpr StatePattern kFault{0x4F, 0x08};

/// Node 1's SDO answers, byte by byte: a write confirmed (0x60), an abort (0x80) with its code.
inline Frame write_ok(std::uint16_t index, std::uint8_t sub) {
  return frame(0x581, {0x60, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub, 0, 0, 0, 0});
}
inline Frame abort_frame(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  return frame(0x581, {0x80, static_cast<std::uint8_t>(index), static_cast<std::uint8_t>(index >> 8), sub,
                       static_cast<std::uint8_t>(code), static_cast<std::uint8_t>(code >> 8),
                       static_cast<std::uint8_t>(code >> 16), static_cast<std::uint8_t>(code >> 24)});
}

inline bool is(std::uint16_t statusword, StatePattern p) { return (statusword & p.mask) == p.value; }

/// A drive and the bus around it. Settings, timing and faults may be changed before power_on().
class DriveHarness {
 public:
  DriveHarness() { timing.heartbeat_ms = 0; }  // most tests do not want heartbeats in the way

  DriveSettings settings{.node_id = kNode};
  DriveTiming timing;
  FaultPlan faults;
  SimDrive::Time now{};

  SimDrive& drive() { return *drive_; }

  Frames power_on() {
    drive_.emplace(settings, timing, faults);
    return copy(drive_->power_on(now));
  }
  /// A frame received at the current time.
  Frames receive(const Frame& f) { return copy(drive_->on_frame(f, now)); }
  /// Time passes by dt, then the drive's timers run.
  Frames wait(SimDrive::Time::duration dt) {
    now += dt;
    return copy(drive_->on_time(now));
  }
  /// One period later, a SYNC.
  Frames sync() {
    now += period();
    return receive(can::encode_sync());
  }
  Frames nmt(can::NmtCommand command, std::uint8_t node = 1) {
    Frame f = can::encode_nmt_all(command);
    f.data[1] = node;
    return receive(f);
  }
  Frames rpdo(std::uint16_t controlword, std::int16_t torque_permille = 0) {
    return receive(can::pack_pdo(can::default_rpdo1(kNode),
                                 {.controlword = controlword, .target_torque_permille = torque_permille}));
  }
  Frames sdo_read(can::ObjectAddress object) { return receive(can::encode_sdo_read_request(kNode, object)); }
  Frames sdo_write(can::ObjectAddress object, can::SdoData data) {
    return receive(can::encode_sdo_write_request(kNode, object, data));
  }

  /// The statusword of the TPDO1 among `frames`, or std::nullopt.
  static std::optional<std::uint16_t> tpdo1_statusword(const Frames& frames) {
    can::ProcessData d;
    for (const Frame& f : frames) {
      if (can::unpack_pdo(can::default_tpdo1(kNode), f, d)) return d.statusword;
    }
    return std::nullopt;
  }

  /// Powered on, CST selected, operational, SYNC running, then shutdown → switch on → enable
  /// operation with zero torque, each confirmed by the statusword: docs/design.md's enable sequence.
  void enable() {
    power_on();
    sdo_write(can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10}));
    nmt(can::NmtCommand::start);
    sync();
    for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
      rpdo(cw);
      sync();
    }
  }

  std::chrono::steady_clock::duration period() const { return seconds(timing.period_s); }
  std::chrono::steady_clock::duration sync_timeout() const { return seconds(timing.sync_timeout_s); }
  static std::chrono::steady_clock::duration seconds(double s) {
    return std::chrono::round<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
  }

  static Frames copy(std::span<const Frame> frames) { return {frames.begin(), frames.end()}; }

 private:
  std::optional<SimDrive> drive_;
};

}  // namespace jointd::simdrive::test
