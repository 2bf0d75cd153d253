#pragma once
// jointd's joint backend, built from its config at start-up (not real-time; logs): the in-process
// plant (backend sim), or the CiA 402 master over every configured CAN bus (backend can): one
// can::Cia402Arm with a Cia402Bus per `can.buses` entry, whose drives are the joints that name
// that bus, in joint order (hal/can/cia402_arm.hpp).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "hal/can/cia402_arm.hpp"
#include "hal/joint_bus.hpp"

namespace jointd {

/// The configured backend; `can` points into `bus` when it is the CiA 402 master.
struct JointBackend {
  std::unique_ptr<hal::JointBus> bus;
  can::Cia402Arm* can = nullptr;
};

/// The master's set-up of bus `bus` (an index into config.can.buses): the global `can:` settings,
/// that bus's interface, name, bitrate and SYNC counter, and the drives of the joints on it.
can::Cia402BusSetup cia402_setup(const DaemonConfig& config, std::size_t bus);

/// The backend the config asks for; for CAN, logs each bus's worst-case load (a warning above
/// 70 %). Throws what the backend's constructor throws (a mapping without a synchronous TPDO).
JointBackend make_backend(const DaemonConfig& config);

/// For each joint, where its drive is ("bus can1, node 2", from Cia402Arm::where), for fault
/// messages; empty strings for the sim backend.
std::vector<std::string> drive_locations(const JointBackend& backend);

/// Logs the SYNC skew between buses at the end of a run (nothing with one bus or the sim backend).
void log_sync_skew(const JointBackend& backend);

}  // namespace jointd
