#include "hal/simdrive/drive_log.hpp"

#include <spdlog/spdlog.h>

#include <string_view>

namespace jointd::simdrive {
namespace {

std::string_view nmt_name(can::NmtState state) {
  switch (state) {
    case can::NmtState::boot_up: return "initialising";
    case can::NmtState::stopped: return "stopped";
    case can::NmtState::operational: return "operational";
    case can::NmtState::pre_operational: return "pre-operational";
  }
  return "invalid";
}

void first_time(int node, std::uint64_t before, std::uint64_t now, std::string_view what) {
  if (before == 0 && now != 0) {
    spdlog::warn("node {}: ignored {} (further ones only counted)", node, what);
  }
}

}  // namespace

DriveLog::DriveLog(std::span<const SimDrive> drives) : drives_(drives) {
  for (const SimDrive& d : drives_) seen_.push_back(look(d));
}

DriveLog::Seen DriveLog::look(const SimDrive& drive) {
  return {drive.nmt_state(), drive.power_state(), drive.error_register(), drive.silent(), drive.counters()};
}

void DriveLog::update() {
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    const SimDrive& drive = drives_[i];
    const int node = drive.node_id().value();
    const Seen now = look(drive);
    Seen& was = seen_[i];
    if (now.nmt != was.nmt) {
      spdlog::info("node {}: NMT {} -> {}", node, nmt_name(was.nmt), nmt_name(now.nmt));
    }
    if (now.power != was.power) {
      spdlog::info("node {}: {} -> {} (statusword 0x{:04X})", node, can::cia402::to_string(was.power),
                   can::cia402::to_string(now.power), drive.statusword());
    }
    if (now.error_register != was.error_register) {
      spdlog::warn("node {}: error register 0x{:02X} -> 0x{:02X}", node, was.error_register, now.error_register);
    }
    if (now.silent && !was.silent) {
      spdlog::warn("node {}: injected fault: the drive is silent from now on", node);
    }
    first_time(node, was.counters.rpdo_wrong_dlc, now.counters.rpdo_wrong_dlc, "an RPDO1 with a wrong DLC");
    first_time(node, was.counters.sdo_wrong_dlc, now.counters.sdo_wrong_dlc, "an SDO request with a DLC other than 8");
    first_time(node, was.counters.nmt_malformed, now.counters.nmt_malformed, "a malformed NMT command");
    first_time(node, was.counters.sync_malformed, now.counters.sync_malformed, "a SYNC with data bytes");
    was = now;
  }
}

void DriveLog::summary(const can::SocketStats& socket) const {
  spdlog::info("socket: {} frames sent, {} dropped (tx queue full), {} received, {} error frames", socket.tx_frames,
               socket.tx_queue_full, socket.rx_frames, socket.rx_error_frames);
  for (const SimDrive& drive : drives_) {
    const DriveCounters& c = drive.counters();
    spdlog::info(
        "node {}: ignored {} RPDO1 with wrong DLC, {} SDO with wrong DLC, {} malformed NMT, "
        "{} malformed SYNC",
        drive.node_id().value(), c.rpdo_wrong_dlc, c.sdo_wrong_dlc, c.nmt_malformed, c.sync_malformed);
    // What the drive was asked to get wrong, as it happened (bench/simdrive-soak compares it).
    spdlog::info(
        "node {}: imperfections: {} SYNC answers skipped, {} TPDOs sent twice, {} SYNCs "
        "ignored after NMT start, {} reboots",
        drive.node_id().value(), c.syncs_skipped, c.tpdos_duplicated, c.syncs_ignored, c.reboots);
    // How the drive was left: what a test of "the joint ends without torque" reads.
    spdlog::info("node {}: at exit {}, NMT {}, applied torque {} permille", drive.node_id().value(),
                 can::cia402::to_string(drive.power_state()), nmt_name(drive.nmt_state()),
                 drive.applied_torque_permille());
  }
}

}  // namespace jointd::simdrive
